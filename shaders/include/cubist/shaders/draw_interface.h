// The interface between the runtime's C++ and the base-mesh shaders, written once in the
// common subset of C++ and GLSL so the two cannot drift apart: vertex attribute locations,
// colour modes and the push-constant block. Shader-side it is included with
// GL_GOOGLE_include_directive; C++-side through the cubist_shaders target.
#ifndef CUBIST_SHADERS_DRAW_INTERFACE_H
#define CUBIST_SHADERS_DRAW_INTERFACE_H

#include "cubist/shaders/glsl_types.h"

#ifdef __cplusplus
namespace cubist::gpu {
#endif

// Vertex attributes of the surface pass (one binding, interleaved).
#define CUBIST_ATTRIB_POSITION 0
#define CUBIST_ATTRIB_NORMAL 1
#define CUBIST_ATTRIB_PATCH 2
#define CUBIST_ATTRIB_IRREGULAR 3

// DrawConstants::colorMode
#define CUBIST_COLOR_SHADED 0
#define CUBIST_COLOR_PATCHES 1
#define CUBIST_COLOR_IRREGULAR 2
#define CUBIST_COLOR_NORMALS 3
// The base pass only: each triangle's patch word is its own colour, sRGB RGBA8 (R in the low
// byte, alpha ignored): the editor's painted surfaces.
#define CUBIST_COLOR_PACKED 4
// base.frag's specialization constant for the colour mode: a shader compiler for a SIMD CPU
// (lavapipe's) runs both sides of a branch under a mask, so every mode would otherwise cost
// what all of them do. DrawConstants::colorMode keeps the same value.
#define CUBIST_SPEC_BASE_COLOR_MODE 2

// Push constants shared by the surface and wire passes. The block uses std430 rules
// (the Vulkan default for push constants); every member here is 16-byte aligned in both
// languages, so the C++ struct has the same layout. 112 bytes: within the 128 that every
// Vulkan device guarantees.
struct DrawConstants {
  mat4 viewProjection;
  vec4 headlight;  // xyz: unit vector towards the camera (a directional headlight)
  vec4 wireColor;  // linear RGB + alpha of the wireframe overlay
  uint colorMode;  // CUBIST_COLOR_*
  uint reserved0;
  uint reserved1;
  uint reserved2;
};

#ifdef __cplusplus
static_assert(sizeof(DrawConstants) == 112, "push-constant layout must match std430");
}  // namespace cubist::gpu
#endif

#endif  // CUBIST_SHADERS_DRAW_INTERFACE_H
