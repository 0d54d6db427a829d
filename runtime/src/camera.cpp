#include "camera.h"

#include <algorithm>
#include <cmath>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

namespace cubist::runtime {

float framingDistance(float radius, float aspect) {
  float halfY = glm::radians(kFieldOfViewYDegrees) * 0.5f;
  float halfX = std::atan(std::tan(halfY) * aspect);
  float half = std::min(halfX, halfY);
  constexpr float kMargin = 1.08f;
  return kMargin * radius / std::sin(half);
}

float distanceForHeightShare(float radius, double share) {
  // The silhouette's half-angle a: tan a = share tan(fovY / 2); and sin a = radius / distance.
  const double half = glm::radians(double(kFieldOfViewYDegrees)) * 0.5;
  return static_cast<float>(double(radius) / std::sin(std::atan(share * std::tan(half))));
}

glm::vec3 eyePosition(const OrbitCamera& camera) {
  float az = glm::radians(camera.azimuthDegrees);
  float el = glm::radians(camera.elevationDegrees);
  glm::vec3 offset(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
  return camera.target + camera.distance * offset;
}

glm::mat4 viewProjection(const OrbitCamera& camera, float aspect, float sceneRadius) {
  glm::vec3 eye = eyePosition(camera);
  // Looking straight up or down makes Y a degenerate up vector; pick Z there.
  glm::vec3 up = std::abs(camera.elevationDegrees) > 89.9f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
  glm::mat4 view = glm::lookAtRH(eye, camera.target, up);
  float nearPlane = std::max(camera.distance - 2.0f * sceneRadius, camera.distance * 1e-3f);
  float farPlane = camera.distance + 2.0f * sceneRadius;
  glm::mat4 projection =
      glm::perspectiveRH_ZO(glm::radians(kFieldOfViewYDegrees), aspect, nearPlane, farPlane);
  projection[1][1] *= -1.0f;  // Vulkan's framebuffer y points down
  return projection * view;
}

}  // namespace cubist::runtime
