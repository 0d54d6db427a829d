#pragma once
// The orbit camera: Vulkan clip space (y down, depth 0..1), right-handed world, Y up.
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace cubist::runtime {

struct OrbitCamera {
  glm::vec3 target{0.0f};
  float azimuthDegrees = 0.0f;
  float elevationDegrees = 0.0f;
  float distance = 1.0f;
};

inline constexpr float kFieldOfViewYDegrees = 40.0f;

// The distance at which a sphere of `radius` fills the view (with a small margin) in both
// directions, for a viewport of `aspect` = width / height.
float framingDistance(float radius, float aspect);

// The distance at which a sphere of `radius` spans `share` (0..1] of the view's height: the
// sphere's silhouette seen from the distance, not its centre's cross-section.
float distanceForHeightShare(float radius, double share);

glm::vec3 eyePosition(const OrbitCamera& camera);
// `sceneRadius` bounds the depth range so the whole object stays between near and far.
glm::mat4 viewProjection(const OrbitCamera& camera, float aspect, float sceneRadius);

}  // namespace cubist::runtime
