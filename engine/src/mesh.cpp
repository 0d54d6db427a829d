#include "cubist/engine/mesh.h"

#include <algorithm>
#include <limits>

#include <glm/geometric.hpp>

namespace cubist {

double BoundingBox::diagonal() const { return glm::length(max - min); }

BoundingBox boundingBox(const std::vector<glm::dvec3>& positions) {
  if (positions.empty()) return {};
  BoundingBox box{glm::dvec3(std::numeric_limits<double>::max()),
                  glm::dvec3(std::numeric_limits<double>::lowest())};
  for (const glm::dvec3& p : positions) {
    box.min = glm::min(box.min, p);
    box.max = glm::max(box.max, p);
  }
  return box;
}

double triangleArea(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  return 0.5 * glm::length(glm::cross(b - a, c - a));
}

int eulerCharacteristic(std::size_t vertexCount, std::size_t edgeCount, std::size_t faceCount) {
  return static_cast<int>(vertexCount) - static_cast<int>(edgeCount) + static_cast<int>(faceCount);
}

int genusFromEuler(int chi, int componentCount) { return (2 * componentCount - chi) / 2; }

}  // namespace cubist
