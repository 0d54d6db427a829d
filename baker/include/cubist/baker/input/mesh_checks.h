#pragma once
// Internal to the mesh loader: the cleaning steps and checks that loadMesh runs on the
// polygon soup, in order. Each check that fails throws InputError with a one-line message
// that starts with "mesh '<file>'" and names the first offending element.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace cubist::mesh_checks {

using Triangle = std::array<uint32_t, 3>;

// Polygons as read, before any repair. Face f uses indices[faceStart[f] .. faceStart[f+1]).
struct PolygonSoup {
  std::vector<glm::dvec3> positions;
  std::vector<uint32_t> faceStart{0};
  std::vector<uint32_t> indices;
  std::size_t faceCount() const { return faceStart.size() - 1; }
};

// What messages need to name a vertex the way the user's file numbers it.
struct MessageContext {
  std::string file;
  const std::vector<glm::dvec3>* positions = nullptr;
  const std::vector<uint32_t>* inputIndex = nullptr;  // current vertex -> index in the file
  std::string vertex(uint32_t v) const;               // "vertex 17 at (x, y, z)"
  [[noreturn]] void fail(const std::string& what) const;
};

std::string formatPoint(const glm::dvec3& p);

// Throws if a coordinate is NaN or infinite.
void checkFinite(const MessageContext& where, const std::vector<glm::dvec3>& positions);

// Polygons with more than three corners become triangles (fan when convex, ear clipping
// in the best-fit plane otherwise). Returns the triangles; counts the polygons split.
std::vector<Triangle> triangulatePolygons(const PolygonSoup& soup, std::size_t& polygonsTriangulated);

// Drops triangles with a repeated corner or an area below relativeArea * diagonal^2.
std::size_t dropDegenerateTriangles(const std::vector<glm::dvec3>& positions,
                                    std::vector<Triangle>& triangles, double relativeArea = 1e-14);

// Drops vertices no triangle uses; inputIndex (in: current -> file index) is remapped.
std::size_t dropUnreferencedVertices(std::vector<glm::dvec3>& positions,
                                     std::vector<Triangle>& triangles,
                                     std::vector<uint32_t>& inputIndex);

// One use of an undirected edge by a triangle corner; sorted by key the uses of one edge
// are adjacent. Corner c of face f is the edge triangles[f][c] -> triangles[f][(c+1)%3].
struct EdgeUse {
  uint64_t key;
  uint32_t face;
  uint32_t corner;
};
std::vector<EdgeUse> sortedEdgeUses(const std::vector<Triangle>& triangles);

// Throws on an edge with more than two faces, or a vertex whose faces form several fans.
// The message ends with `remedy()` (what to do), asked for only when it fails.
void checkManifold(const MessageContext& where, const std::vector<Triangle>& triangles,
                   const std::vector<EdgeUse>& edges, const std::function<std::string()>& remedy);

// Flips faces so that neighbours agree (each component keeps the orientation most of its
// faces had) and returns the component of every face; componentCount receives the count.
// Throws if a component is not orientable.
std::vector<uint32_t> orientConsistently(const MessageContext& where, std::vector<Triangle>& triangles,
                                         const std::vector<EdgeUse>& edges,
                                         std::size_t& componentCount);

// Keeps the faces of the component with most faces (and the vertices they use).
void keepLargestComponent(std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
                          std::vector<uint32_t>& inputIndex, const std::vector<uint32_t>& component,
                          std::size_t componentCount);

double signedVolume(const std::vector<glm::dvec3>& positions, const std::vector<Triangle>& triangles);

}  // namespace cubist::mesh_checks
