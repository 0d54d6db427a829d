#include "acc_reference.h"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include <glm/geometric.hpp>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include "cubist/engine/polycube.h"

namespace cubist::acc_test {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// A primvar in OpenSubdiv's interpolation protocol, in double.
struct OsdPoint {
  glm::dvec3 p{0.0};
  void Clear(void* = nullptr) { p = glm::dvec3(0.0); }
  void AddWithWeight(const OsdPoint& src, double weight) { p += weight * src.p; }
};

struct Descriptor {
  std::vector<int> counts;
  std::vector<Far::Index> indices;
  Far::TopologyDescriptor descriptor;
};

std::unique_ptr<Far::TopologyRefiner> makeRefiner(const QuadMesh& mesh) {
  Descriptor d;
  d.counts.assign(mesh.quads.size(), 4);
  for (const auto& q : mesh.quads) {
    for (uint32_t v : q) d.indices.push_back(static_cast<Far::Index>(v));
  }
  d.descriptor.numVertices = static_cast<int>(mesh.positions.size());
  d.descriptor.numFaces = static_cast<int>(mesh.quads.size());
  d.descriptor.numVertsPerFace = d.counts.data();
  d.descriptor.vertIndicesPerFace = d.indices.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(d.descriptor, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  if (!refiner) throw std::runtime_error("OpenSubdiv refused the test mesh");
  return refiner;
}

// Values of all refined levels, back to back, as OpenSubdiv's patch tables index them.
std::vector<OsdPoint> refinedValues(const Far::TopologyRefiner& refiner, const QuadMesh& mesh,
                                    std::size_t extra) {
  std::vector<OsdPoint> values(static_cast<std::size_t>(refiner.GetNumVerticesTotal()) + extra);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) values[i].p = mesh.positions[i];
  Far::PrimvarRefinerReal<double> primvar(refiner);
  OsdPoint* src = values.data();
  for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
    OsdPoint* dst = src + refiner.GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  return values;
}

}  // namespace

QuadMesh cubeMesh() {
  QuadMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.positions.emplace_back(i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0);
  }
  // Faces as axis/side; each is oriented outwards by checking its normal against the centre.
  const std::array<std::array<uint32_t, 4>, 6> faces = {{{0, 2, 6, 4}, {1, 3, 7, 5},
                                                          {0, 1, 5, 4}, {2, 3, 7, 6},
                                                          {0, 1, 3, 2}, {4, 5, 7, 6}}};
  for (auto q : faces) {
    const auto& x = mesh.positions;
    const glm::dvec3 n = glm::cross(x[q[1]] - x[q[0]], x[q[3]] - x[q[0]]);
    if (glm::dot(n, x[q[0]] + x[q[2]]) < 0.0) std::swap(q[1], q[3]);
    mesh.quads.push_back(q);
  }
  return mesh;
}

QuadMesh subdivide(const QuadMesh& mesh, int levels) {
  auto refiner = makeRefiner(mesh);
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
  const auto values = refinedValues(*refiner, mesh, 0);
  const auto& last = refiner->GetLevel(levels);
  const std::size_t offset = values.size() - static_cast<std::size_t>(last.GetNumVertices());
  QuadMesh out;
  for (int v = 0; v < last.GetNumVertices(); ++v) {
    out.positions.push_back(values[offset + static_cast<std::size_t>(v)].p);
  }
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    const auto fv = last.GetFaceVertices(f);
    out.quads.push_back({static_cast<uint32_t>(fv[0]), static_cast<uint32_t>(fv[1]),
                         static_cast<uint32_t>(fv[2]), static_cast<uint32_t>(fv[3])});
  }
  return out;
}

QuadMesh torusMesh(int rings, int segments) {
  QuadMesh mesh;
  const double twoPi = 2.0 * std::numbers::pi;
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const double theta = twoPi * i / rings;
      const double phi = twoPi * j / segments;
      const double r = 0.8 * (1.0 + 0.2 * std::sin(3.0 * theta + 2.0 * phi));
      mesh.positions.emplace_back((2.0 + r * std::cos(phi)) * std::cos(theta), r * std::sin(phi),
                                  (2.0 + r * std::cos(phi)) * std::sin(theta));
    }
  }
  auto id = [&](int i, int j) {
    return static_cast<uint32_t>((i % rings) * segments + (j % segments));
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      mesh.quads.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)});
    }
  }
  return mesh;
}

QuadMesh tripodMesh(int split) {
  Polycube polycube;
  polycube.cells = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  polycube.baseSplit = split;
  return buildPolycubeSurface(polycube, "tripod").mesh;
}

QuadMesh bunnyPolycubeMesh() {
  const std::string path = std::string(CUBIST_CONTENT_DIR) + "/bunny-small.polycube.json";
  return buildPolycubeSurface(readPolycube(path), path).mesh;
}

double bboxDiagonal(const QuadMesh& mesh) { return boundingBox(mesh.positions).diagonal(); }

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

std::vector<std::array<EdgeNeighbour, 4>> edgeNeighbours(const QuadMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, EdgeNeighbour> directed;
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    for (int k = 0; k < 4; ++k) {
      directed[{mesh.quads[f][k], mesh.quads[f][(k + 1) % 4]}] = {f, k};
    }
  }
  std::vector<std::array<EdgeNeighbour, 4>> out(mesh.quads.size());
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    for (int k = 0; k < 4; ++k) {
      out[f][k] = directed.at({mesh.quads[f][(k + 1) % 4], mesh.quads[f][k]});
    }
  }
  return out;
}

glm::vec2 edgeParameter(int edge, float w) {
  switch (edge) {
    case 0: return {w, 0.0f};
    case 1: return {1.0f, w};
    case 2: return {w, 1.0f};
    default: return {0.0f, w};
  }
}

struct LimitSurface::Impl {
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::unique_ptr<Far::PatchTable> table;
  std::unique_ptr<Far::PatchMap> map;
  std::vector<OsdPoint> values;
};

LimitSurface::LimitSurface(const QuadMesh& mesh, int isolationLevel) : impl_(new Impl) {
  impl_->refiner = makeRefiner(mesh);
  Far::PatchTableFactory::Options options(static_cast<unsigned>(isolationLevel));
  options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  options.SetPatchPrecision<double>();
  impl_->refiner->RefineAdaptive(options.GetRefineAdaptiveOptions());
  impl_->table.reset(Far::PatchTableFactory::Create(*impl_->refiner, options));
  const auto local = static_cast<std::size_t>(impl_->table->GetNumLocalPoints());
  impl_->values = refinedValues(*impl_->refiner, mesh, local);
  if (local > 0) {
    const std::size_t refined = impl_->values.size() - local;
    impl_->table->GetLocalPointStencilTable<double>()->UpdateValues(
        impl_->values.data(), impl_->values.data() + refined);
  }
  impl_->map = std::make_unique<Far::PatchMap>(*impl_->table);
}

LimitSurface::~LimitSurface() = default;

LimitSurface::Sample LimitSurface::evaluate(uint32_t face, double u, double v) const {
  const auto* handle = impl_->map->FindPatch(static_cast<int>(face), u, v);
  if (handle == nullptr) throw std::runtime_error("OpenSubdiv found no patch");
  double wP[20];
  double wDu[20];
  double wDv[20];
  impl_->table->EvaluateBasis(*handle, u, v, wP, wDu, wDv);
  const auto cvs = impl_->table->GetPatchVertices(*handle);
  Sample s{glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
  for (int i = 0; i < cvs.size(); ++i) {
    const glm::dvec3& p = impl_->values[static_cast<std::size_t>(cvs[i])].p;
    s.position += wP[i] * p;
    s.du += wDu[i] * p;
    s.dv += wDv[i] * p;
  }
  return s;
}

}  // namespace cubist::acc_test
