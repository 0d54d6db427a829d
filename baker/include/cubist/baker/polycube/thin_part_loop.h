#pragma once
// The stroke the automatic polycube draws around a thin part it gives a column of its own.
#include <vector>

#include <glm/vec3.hpp>

namespace cubist {

// A closed stroke around a thin part given its own column: a loop of M's vertices around it, and
// points around the column on P (a stroke's two sides need not have as many points).
struct ThinPartLoop {
  std::vector<glm::dvec3> meshPoints, polycubePoints;
};

}  // namespace cubist
