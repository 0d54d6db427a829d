// loadMesh: read the file as a polygon soup through OpenMesh's readers, then clean and
// check it (mesh_checks.cpp) and optionally close its holes (hole_filling.cpp).
//
// OpenMesh's own mesh importer builds a halfedge mesh while reading and silently drops
// every face it cannot add (non-manifold "complex edge"/"complex vertex"), which would
// hide exactly the defects the checks must report. So the readers feed SoupImporter,
// which only collects coordinates and index lists. PLY files with triangle strips, which
// OpenMesh does not read, go through ply_strips.cpp instead.
#include "cubist/baker/input/mesh_input.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <limits>
#include <string>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "cubist/baker/input/hole_filling.h"
#include "cubist/baker/input/ply_strips.h"
#include "cubist/engine/error.h"
#include "cubist/baker/input/mesh_checks.h"

namespace cubist {

namespace {

using mesh_checks::PolygonSoup;
using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;
using OpenMesh::Attributes::StatusInfo;

// Collects what a reader sends: positions and face index lists, and with `greys` the mean of
// each vertex colour's red, green and blue in [0, 1] (NaN where a vertex has none). Everything
// else (normals, texture coordinates, status) is accepted and ignored.
class SoupImporter final : public OpenMesh::IO::BaseImporter {
public:
  explicit SoupImporter(PolygonSoup& soup, std::vector<float>* greys = nullptr) : soup_(soup), greys_(greys) {}

  VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    return add_vertex(OpenMesh::Vec3d(double(p[0]), double(p[1]), double(p[2])));
  }
  VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
    soup_.positions.emplace_back(p[0], p[1], p[2]);
    if (greys_) greys_->push_back(std::numeric_limits<float>::quiet_NaN());
    return VertexHandle(static_cast<int>(soup_.positions.size() - 1));
  }
  VertexHandle add_vertex() override { return add_vertex(OpenMesh::Vec3d(0.0, 0.0, 0.0)); }
  void set_point(VertexHandle vh, const OpenMesh::Vec3f& p) override {
    if (vh.is_valid() && static_cast<std::size_t>(vh.idx()) < soup_.positions.size())
      soup_.positions[static_cast<std::size_t>(vh.idx())] = {double(p[0]), double(p[1]), double(p[2])};
  }

  FaceHandle add_face(const VHandles& corners) override {
    const std::size_t face = soup_.faceCount() + rejectedFaces_;
    for (const VertexHandle& vh : corners) {
      if (vh.is_valid() && static_cast<std::size_t>(vh.idx()) < soup_.positions.size()) continue;
      if (badIndexFace_ < 0) {
        badIndexFace_ = static_cast<long>(face);
        badIndex_ = vh.idx();
      }
      ++rejectedFaces_;
      return FaceHandle();
    }
    for (const VertexHandle& vh : corners) soup_.indices.push_back(static_cast<uint32_t>(vh.idx()));
    soup_.faceStart.push_back(static_cast<uint32_t>(soup_.indices.size()));
    return FaceHandle(static_cast<int>(soup_.faceCount() - 1));
  }

  // The first face that used a vertex index the file does not have, if any.
  long badIndexFace() const { return badIndexFace_; }
  int badIndex() const { return badIndex_; }

  // Only the OM format builds halfedges directly; a soup has none.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }

  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3d&) override {}
  void set_color(VertexHandle vh, const OpenMesh::Vec3uc& c) override {
    setGrey(vh, (float(c[0]) + float(c[1]) + float(c[2])) / (3.0f * 255.0f));
  }
  void set_color(VertexHandle vh, const OpenMesh::Vec4uc& c) override {
    setGrey(vh, (float(c[0]) + float(c[1]) + float(c[2])) / (3.0f * 255.0f));
  }
  void set_color(VertexHandle vh, const OpenMesh::Vec3f& c) override { setGrey(vh, (c[0] + c[1] + c[2]) / 3.0f); }
  void set_color(VertexHandle vh, const OpenMesh::Vec4f& c) override { setGrey(vh, (c[0] + c[1] + c[2]) / 3.0f); }
  void set_texcoord(VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_status(VertexHandle, const StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(HalfedgeHandle, const StatusInfo&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(EdgeHandle, const StatusInfo&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4f&) override {}
  void set_status(FaceHandle, const StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

  size_t n_vertices() const override { return soup_.positions.size(); }
  size_t n_faces() const override { return soup_.faceCount(); }
  size_t n_edges() const override { return 0; }

private:
  void setGrey(VertexHandle vh, float grey) {
    if (greys_ && vh.is_valid() && static_cast<std::size_t>(vh.idx()) < greys_->size())
      (*greys_)[static_cast<std::size_t>(vh.idx())] = std::clamp(grey, 0.0f, 1.0f);
  }

  PolygonSoup& soup_;
  std::vector<float>* greys_;
  std::size_t rejectedFaces_ = 0;
  long badIndexFace_ = -1;
  int badIndex_ = 0;
};

[[noreturn]] void cannotRead(const std::filesystem::path& path, const std::string& why) {
  throw InputError("cannot read mesh '" + path.string() + "': " + why);
}

// OpenMesh reports through its own global streams; the loader reports through
// InputError, so those are muted while reading (and restored afterwards).
class MutedOpenMeshLog {
public:
  MutedOpenMeshLog() : log_(::omlog().is_enabled()), err_(::omerr().is_enabled()), out_(::omout().is_enabled()) {
    ::omlog().disable();
    ::omerr().disable();
    ::omout().disable();
  }
  ~MutedOpenMeshLog() {
    if (log_) ::omlog().enable();
    if (err_) ::omerr().enable();
    if (out_) ::omout().enable();
  }
  MutedOpenMeshLog(const MutedOpenMeshLog&) = delete;
  MutedOpenMeshLog& operator=(const MutedOpenMeshLog&) = delete;

private:
  bool log_, err_, out_;
};

// OpenMesh's OBJ reader skips a "v" line whose coordinates do not parse as floats (which
// includes nan and inf), shifting every later vertex. A second look at the text names
// that vertex instead of failing later with a confusing index error.
void checkObjVertexLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t lineNumber = 0, vertex = 0;
  while (std::getline(in, line)) {
    ++lineNumber;
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line.compare(start, 2, "v ") != 0) continue;
    const char* cursor = line.c_str() + start + 2;
    for (int axis = 0; axis < 3; ++axis) {
      while (*cursor == ' ' || *cursor == '\t') ++cursor;
      char* end = nullptr;
      const double value = std::strtod(cursor, &end);
      const std::string where = "mesh '" + path.string() + "' has a";
      if (end == cursor)
        throw InputError(where + "n unreadable coordinate at vertex " + std::to_string(vertex) + " (line " +
                         std::to_string(lineNumber) + "); fix or remove that vertex and export again");
      if (!std::isfinite(value))
        throw InputError(where + " non-finite coordinate at vertex " + std::to_string(vertex) + " (" +
                         "xyz"[axis] + " = " + std::string(cursor, static_cast<std::size_t>(end - cursor)) + ", line " + std::to_string(lineNumber) +
                         "); fix or remove that vertex and export again");
      cursor = end;
    }
    ++vertex;
  }
}

PolygonSoup readSoup(const std::filesystem::path& path, std::vector<float>* greys = nullptr) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) cannotRead(path, "no such file; check the path");
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".obj" && extension != ".ply" && extension != ".off" && extension != ".stl")
    cannotRead(path, "unknown extension '" + path.extension().string() + "'; use .obj, .ply, .off or .stl");
  if (extension == ".ply" && plyHasTriangleStrips(path)) return readPlyWithStrips(path, greys);
  PolygonSoup soup;
  SoupImporter importer(soup, greys);
  OpenMesh::IO::Options options;
  if (greys) options += OpenMesh::IO::Options::VertexColor;
  bool ok = false;
  {
    MutedOpenMeshLog muted;
    try {
      ok = OpenMesh::IO::IOManager().read(path.string(), importer, options);
    } catch (const std::exception&) {  // e.g. bad_alloc from a header with an absurd count
      ok = false;
    }
  }
  if (!ok)
    cannotRead(path, "the file is damaged or not a valid " + extension.substr(1) +
                         " file; export it again as OBJ, PLY, OFF or STL");
  if (extension == ".obj") checkObjVertexLines(path);  // before the index check it explains
  if (importer.badIndexFace() >= 0)
    throw InputError("mesh '" + path.string() + "': face " + std::to_string(importer.badIndexFace()) +
                     " uses vertex index " + std::to_string(importer.badIndex()) + " but the file has " +
                     std::to_string(soup.positions.size()) + " vertices (numbered from 0); export it again");
  return soup;
}

// Refused without --repair: the message says what the repair would change, found by running it
// on a copy (only on this failing path).
void checkManifoldOrSuggestRepair(const mesh_checks::MessageContext& where, const MeshLoadOptions& options,
                                  const std::vector<glm::dvec3>& positions,
                                  const std::vector<mesh_checks::Triangle>& triangles,
                                  const std::vector<uint32_t>& inputIndex,
                                  const std::vector<mesh_checks::EdgeUse>& edges) {
  const auto suggestRepair = [&] {
    if (options.repair)  // the repair ran and this is what it could not resolve
      return std::string("--repair could not resolve it; repair the mesh in a modelling tool and export it again");
    std::vector<glm::dvec3> p = positions;
    std::vector<mesh_checks::Triangle> t = triangles;
    std::vector<uint32_t> index = inputIndex;
    MeshRepairReport would;
    repairDegenerateAndDuplicateFaces(p, t, options.repairOptions, would);
    repairNonManifold(p, t, index, options.repairOptions, would);
    return "use --repair to fix it (here: " + describeRepair(would) +
           "), or repair the mesh in a modelling tool and export it again";
  };
  mesh_checks::checkManifold(where, triangles, edges, suggestRepair);
}

// Several components: refused, or all but the largest dropped with --largest-component.
void keepOneComponent(const mesh_checks::MessageContext& where, const MeshLoadOptions& options,
                      const std::vector<mesh_checks::EdgeUse>& edges, std::vector<uint32_t>& inputIndex,
                      LoadedMesh& result) {
  namespace mc = mesh_checks;
  std::vector<glm::dvec3>& positions = result.mesh.positions;
  std::vector<mc::Triangle>& triangles = result.mesh.triangles;
  std::size_t componentCount = 0;
  const std::vector<uint32_t> component = mc::orientConsistently(where, triangles, edges, componentCount);
  if (componentCount <= 1) return;
  if (!options.largestComponent) {
    std::vector<std::size_t> size(componentCount, 0);
    for (uint32_t c : component) ++size[c];
    const std::size_t largest = *std::max_element(size.begin(), size.end());
    const bool othersTiny = std::all_of(size.begin(), size.end(), [&](std::size_t n) {
      return n == largest || static_cast<double>(n) < options.repairOptions.tinyComponentFraction * double(largest);
    });
    where.fail("has " + std::to_string(componentCount) + " connected components (the largest has " +
               std::to_string(largest) + " of " + std::to_string(triangles.size()) + " triangles); use " +
               (othersTiny && !options.repair ? "--repair to drop the tiny ones, " : "") +
               "--largest-component to keep only the largest, or merge them");
  }
  mc::keepLargestComponent(positions, triangles, inputIndex, component, componentCount);
  result.report.componentsDropped = componentCount - 1;
}

// Boundary loops: refused, or filled with --fill-holes.
void closeHoles(const mesh_checks::MessageContext& where, const MeshLoadOptions& options,
                std::vector<uint32_t>& inputIndex, LoadedMesh& result) {
  namespace mc = mesh_checks;
  std::vector<mc::Triangle>& triangles = result.mesh.triangles;
  const std::vector<std::vector<uint32_t>> loops = findBoundaryLoops(triangles);
  if (loops.empty()) return;
  std::size_t boundaryEdges = 0;
  for (const auto& loop : loops) boundaryEdges += loop.size();
  if (!options.fillHoles)
    where.fail("is not closed: " + std::to_string(loops.size()) + " boundary loop(s) with " +
               std::to_string(boundaryEdges) + " edges in all (the first passes " + where.vertex(loops.front().front()) +
               "); use --fill-holes to close them, or close them in a modelling tool");
  HoleFillingResult filled;
  try {
    filled = fillHoles(result.mesh);
  } catch (const InputError& error) {
    where.fail(error.what());
  }
  result.report.holesFilled = filled.holesFilled;
  result.report.holeTrianglesAdded = filled.trianglesAdded;
  result.report.holesInflated = filled.holesInflated;
  // The patch must leave a closed manifold; anything else is a bug in the filler.
  inputIndex.resize(result.mesh.positions.size(), 0);
  const std::vector<mc::EdgeUse> edges = mc::sortedEdgeUses(triangles);
  mc::checkManifold(where, triangles, edges, [] { return std::string("(a bug in the hole filling)"); });
  CUBIST_ASSERT(findBoundaryLoops(triangles).empty(), "hole filling left a boundary");
}

}  // namespace

LoadedMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  namespace mc = mesh_checks;
  PolygonSoup soup = readSoup(path);
  LoadedMesh result;
  MeshLoadReport& report = result.report;
  report.inputVertices = soup.positions.size();
  report.inputFaces = soup.faceCount();
  std::vector<uint32_t> inputIndex(soup.positions.size());
  for (uint32_t v = 0; v < inputIndex.size(); ++v) inputIndex[v] = v;
  std::vector<glm::dvec3>& positions = result.mesh.positions;
  std::vector<mc::Triangle>& triangles = result.mesh.triangles;
  const mc::MessageContext where{path.string(), &positions, &inputIndex};

  if (soup.faceCount() == 0)
    where.fail("has no faces (" + std::to_string(soup.positions.size()) +
               " vertices, a point cloud?); give a surface mesh with triangles or polygons");
  mc::checkFinite(where, soup.positions);
  triangles = mc::triangulatePolygons(soup, report.polygonsTriangulated);
  positions = std::move(soup.positions);
  report.repaired = options.repair;
  if (options.repair) repairDegenerateAndDuplicateFaces(positions, triangles, options.repairOptions, report.repair);
  report.degenerateFacesDropped = mc::dropDegenerateTriangles(positions, triangles);
  if (triangles.empty())
    where.fail("has only degenerate faces (repeated corners or zero area); give a surface mesh");
  if (options.repair) repairNonManifold(positions, triangles, inputIndex, options.repairOptions, report.repair);
  report.unreferencedVerticesDropped = mc::dropUnreferencedVertices(positions, triangles, inputIndex);

  const std::vector<mc::EdgeUse> edges = mc::sortedEdgeUses(triangles);
  checkManifoldOrSuggestRepair(where, options, positions, triangles, inputIndex, edges);
  keepOneComponent(where, options, edges, inputIndex, result);
  closeHoles(where, options, inputIndex, result);

  // Closed and consistently oriented: a negative volume means the faces point inwards.
  if (mc::signedVolume(positions, triangles) < 0.0)
    for (mc::Triangle& t : triangles) std::swap(t[1], t[2]);

  const std::size_t edgeCount = triangles.size() * 3 / 2;  // closed: every edge has two faces
  report.genus = genusFromEuler(eulerCharacteristic(positions.size(), edgeCount, triangles.size()));
  return result;
}

PaintedSurface loadPaintedSurface(const std::filesystem::path& path) {
  std::vector<float> greys;
  PolygonSoup soup = readSoup(path, &greys);
  const std::string where = "weights '" + path.string() + "'";
  if (soup.faceCount() == 0)
    throw InputError(where + ": has no faces; give the painted mesh itself, with its triangles");
  const auto uncoloured = std::find_if(greys.begin(), greys.end(), [](float g) { return std::isnan(g); });
  if (uncoloured != greys.end())
    throw InputError(where + ": vertex " + std::to_string(uncoloured - greys.begin()) +
                     " has no colour (the weights are the vertex colours: white 1, black 0); paint every "
                     "vertex and export with vertex colours (PLY, OFF or OBJ)");
  mesh_checks::checkFinite({path.string(), &soup.positions, nullptr}, soup.positions);
  std::size_t triangulated = 0;
  PaintedSurface painted;
  painted.mesh.triangles = mesh_checks::triangulatePolygons(soup, triangulated);
  painted.mesh.positions = std::move(soup.positions);
  mesh_checks::dropDegenerateTriangles(painted.mesh.positions, painted.mesh.triangles);
  if (painted.mesh.triangles.empty())
    throw InputError(where + ": has only degenerate faces; give the painted mesh itself");
  painted.weights = std::move(greys);
  return painted;
}

}  // namespace cubist
