// The GLSL types that the C++/GLSL interface headers (draw_interface.h, patch_interface.h)
// are written in, named the same on the C++ side: GLM's, in namespace cubist::gpu. In GLSL
// this header is empty; the interface headers open cubist::gpu themselves for C++.
#ifndef CUBIST_SHADERS_GLSL_TYPES_H
#define CUBIST_SHADERS_GLSL_TYPES_H

#ifdef __cplusplus
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace cubist::gpu {
using mat4 = glm::mat4;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using uint = std::uint32_t;
}  // namespace cubist::gpu
#endif

#endif  // CUBIST_SHADERS_GLSL_TYPES_H
