// Reverse subdivision: S_0's control positions x minimise |A x - b|^2 + lambda |L x|^2, where
// row i of A holds the Catmull-Clark limit-surface weights of sample i over S_0's control
// vertices (an OpenSubdiv limit stencil) and b holds the targets. The normal equations are
// small (one unknown per base vertex) and are solved directly.
#include "cubist/baker/base/base_fit.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include "cubist/baker/common/catmark_refiner.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

using SparseMatrix = Eigen::SparseMatrix<double>;
using StencilTable = Far::StencilTableReal<double>;
using LimitStencilTable = Far::LimitStencilTableReal<double>;
using LimitFactory = Far::LimitStencilTableFactoryReal<double>;

Far::PatchTableFactory::Options patchOptions(int isolationLevel) {
  Far::PatchTableFactory::Options options(static_cast<unsigned>(isolationLevel));
  options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  // Double-precision local points: float stencils would cap the fit near 1e-7 relative.
  options.SetPatchPrecision<double>();
  return options;
}

std::unique_ptr<Far::TopologyRefiner> adaptiveRefiner(const QuadMesh& mesh, int isolationLevel) {
  std::unique_ptr<Far::TopologyRefiner> refiner = detail::catmarkRefiner(mesh);
  // Regular faces are exact bicubic patches at level 0; only faces at irregular vertices
  // are refined, and the factory needs that refinement before it can build patches.
  refiner->RefineAdaptive(patchOptions(isolationLevel).GetRefineAdaptiveOptions());
  return refiner;
}

// Stencils of every refined vertex and every Gregory end-cap point, each factorised down to
// the level-0 control vertices, so that limit stencils built on them are rows over S_0.
std::unique_ptr<const StencilTable> coarseVertexStencils(const Far::TopologyRefiner& refiner,
                                                         const Far::PatchTable& patches) {
  Far::StencilTableFactoryReal<double>::Options options;
  options.generateIntermediateLevels = true;   // adaptive patches use vertices of every level
  options.factorizeIntermediateLevels = true;  // expressed over level 0, not the previous level
  options.generateControlVerts = true;         // patches at level 0 index the control vertices
  options.generateOffsets = true;
  std::unique_ptr<const StencilTable> refined(
      Far::StencilTableFactoryReal<double>::Create(refiner, options));
  const StencilTable* localPoints = patches.GetLocalPointStencilTable<double>();
  if (localPoints == nullptr) return refined;
  return std::unique_ptr<const StencilTable>(
      Far::StencilTableFactoryReal<double>::AppendLocalPointStencilTable(
          refiner, refined.get(), localPoints, /*factorize=*/true));
}

// Samples grouped by face: order[faceBegin[f] .. faceBegin[f + 1]) are face f's samples.
// Row k (sample order[k]) of A is vertex/weight[rowBegin[k] .. rowBegin[k + 1]).
struct SampleStencils {
  std::vector<uint32_t> order;
  std::vector<std::size_t> faceBegin;
  std::vector<std::size_t> rowBegin;
  std::vector<int> vertex;
  std::vector<double> weight;
};

void groupByFace(std::size_t faceCount, const std::vector<uint32_t>& sampleFace, SampleStencils& result) {
  result.faceBegin.assign(faceCount + 1, 0);
  for (uint32_t face : sampleFace) ++result.faceBegin[face + 1];
  for (std::size_t f = 0; f < faceCount; ++f) result.faceBegin[f + 1] += result.faceBegin[f];
  result.order.resize(sampleFace.size());
  std::vector<std::size_t> next(result.faceBegin.begin(), result.faceBegin.end() - 1);
  for (std::size_t i = 0; i < sampleFace.size(); ++i)
    result.order[next[sampleFace[i]]++] = static_cast<uint32_t>(i);
}

// One limit stencil table per chunk of faces, built in parallel (the factory is serial and
// is most of the fit's time), then concatenated in face order.
SampleStencils limitStencils(const Far::TopologyRefiner& refiner, int isolationLevel,
                             std::size_t faceCount, const std::vector<uint32_t>& sampleFace,
                             const std::vector<glm::dvec2>& sampleUv) {
  SampleStencils result;
  groupByFace(faceCount, sampleFace, result);
  std::vector<double> s(sampleFace.size()), t(sampleFace.size());
  for (std::size_t k = 0; k < result.order.size(); ++k) {
    s[k] = sampleUv[result.order[k]].x;
    t[k] = sampleUv[result.order[k]].y;
  }
  constexpr std::size_t chunkSamples = 16384;
  std::vector<LimitFactory::LocationArrayVec> chunks(1);
  std::size_t inChunk = 0;
  for (std::size_t f = 0; f < faceCount; ++f) {
    const std::size_t begin = result.faceBegin[f], count = result.faceBegin[f + 1] - begin;
    if (count == 0) continue;
    if (inChunk >= chunkSamples) {
      chunks.emplace_back();
      inChunk = 0;
    }
    LimitFactory::LocationArray array;
    array.ptexIdx = static_cast<int>(f);  // an all-quad mesh has one ptex face per face
    array.numLocations = static_cast<int>(count);
    array.s = s.data() + begin;
    array.t = t.data() + begin;
    chunks.back().push_back(array);
    inChunk += count;
  }

  const std::unique_ptr<const Far::PatchTable> patches(
      Far::PatchTableFactory::Create(refiner, patchOptions(isolationLevel)));
  const std::unique_ptr<const StencilTable> vertexStencils = coarseVertexStencils(refiner, *patches);
  LimitFactory::Options limitOptions;
  limitOptions.generate1stDerivatives = false;  // positions only
  std::vector<std::unique_ptr<const LimitStencilTable>> tables(chunks.size());
#pragma omp parallel for schedule(dynamic)
  for (std::size_t c = 0; c < chunks.size(); ++c)
    tables[c].reset(
        LimitFactory::Create(refiner, chunks[c], vertexStencils.get(), patches.get(), limitOptions));

  result.rowBegin.assign(1, 0);
  for (const auto& table : tables) {
    CUBIST_ASSERT(table != nullptr, "OpenSubdiv did not build limit stencils");
    const std::vector<int>& sizes = table->GetSizes();
    const std::vector<Far::Index>& offsets = table->GetOffsets();
    const std::vector<Far::Index>& indices = table->GetControlIndices();
    const std::vector<double>& weights = table->GetWeights();
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      const auto first = static_cast<std::size_t>(offsets[k]);
      for (std::size_t e = first; e < first + static_cast<std::size_t>(sizes[k]); ++e) {
        result.vertex.push_back(indices[e]);
        result.weight.push_back(weights[e]);
      }
      result.rowBegin.push_back(result.vertex.size());
    }
  }
  // The factory skips a location that no patch covers rather than failing.
  CUBIST_ASSERT(result.rowBegin.size() == sampleFace.size() + 1,
                "OpenSubdiv did not place every sample on a patch");
  return result;
}

struct NormalEquations {
  SparseMatrix AtA;
  Eigen::MatrixX3d Atb;
};

// Face by face: a face's samples only see the control vertices around that face, so their
// rows form a small dense block W whose Gram matrix W^T W is formed densely (fast) and then
// scattered into the global sparse A^T A. The faces run in parallel, each product on one
// thread: Eigen does not split a product inside a parallel region, and splitting every small
// one spun its threads badly whenever other bakes shared the cores (several times slower
// there, and slower alone too). The blocks are scattered in face order, so the sums do not
// depend on the thread count.
struct FaceBlock {
  std::vector<int> support;  // the face's control vertices
  Eigen::MatrixXd gram;
  Eigen::MatrixX3d projected;
};

FaceBlock faceBlock(const SampleStencils& stencils, const std::vector<glm::dvec3>& targets, std::size_t f,
                    std::vector<int>& localIndex) {
  FaceBlock block;
  const std::size_t begin = stencils.faceBegin[f], end = stencils.faceBegin[f + 1];
  for (std::size_t e = stencils.rowBegin[begin]; e < stencils.rowBegin[end]; ++e) {
    const int v = stencils.vertex[e];
    if (localIndex[static_cast<std::size_t>(v)] < 0) {
      localIndex[static_cast<std::size_t>(v)] = static_cast<int>(block.support.size());
      block.support.push_back(v);
    }
  }
  const auto rows = static_cast<Eigen::Index>(end - begin);
  const auto cols = static_cast<Eigen::Index>(block.support.size());
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(rows, cols);
  Eigen::MatrixX3d B(rows, 3);
  for (std::size_t k = begin; k < end; ++k) {
    const auto row = static_cast<Eigen::Index>(k - begin);
    for (std::size_t e = stencils.rowBegin[k]; e < stencils.rowBegin[k + 1]; ++e)
      W(row, localIndex[static_cast<std::size_t>(stencils.vertex[e])]) += stencils.weight[e];
    const glm::dvec3& target = targets[stencils.order[k]];
    B.row(row) << target.x, target.y, target.z;
  }
  block.gram = W.transpose() * W;
  block.projected = W.transpose() * B;
  for (int v : block.support) localIndex[static_cast<std::size_t>(v)] = -1;
  return block;
}

NormalEquations normalEquations(const SampleStencils& stencils, const std::vector<glm::dvec3>& targets,
                                std::size_t vertexCount) {
  const std::size_t faces = stencils.faceBegin.size() - 1;
  std::vector<FaceBlock> blocks(faces);
#pragma omp parallel
  {
    std::vector<int> localIndex(vertexCount, -1);
#pragma omp for schedule(dynamic, 4)
    for (std::size_t f = 0; f < faces; ++f)
      if (stencils.faceBegin[f] != stencils.faceBegin[f + 1]) blocks[f] = faceBlock(stencils, targets, f, localIndex);
  }
  NormalEquations result;
  result.Atb = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(vertexCount), 3);
  std::vector<Eigen::Triplet<double>> triplets;
  for (const FaceBlock& block : blocks) {
    const auto cols = static_cast<Eigen::Index>(block.support.size());
    for (Eigen::Index a = 0; a < cols; ++a) {
      result.Atb.row(block.support[static_cast<std::size_t>(a)]) += block.projected.row(a);
      for (Eigen::Index c = 0; c < cols; ++c)
        triplets.emplace_back(block.support[static_cast<std::size_t>(a)], block.support[static_cast<std::size_t>(c)],
                              block.gram(a, c));
    }
  }
  const auto n = static_cast<Eigen::Index>(vertexCount);
  result.AtA.resize(n, n);
  result.AtA.setFromTriplets(triplets.begin(), triplets.end());
  return result;
}

// L x = x_i - mean of x_i's edge neighbours: its kernel is the constants, which no limit
// stencil row annihilates (each row's weights sum to 1), so A^T A + lambda L^T L is definite
// as soon as each connected component has one sample.
SparseMatrix uniformLaplacian(const QuadMesh& mesh) {
  std::vector<std::vector<uint32_t>> neighbours(mesh.positions.size());
  for (const auto& quad : mesh.quads)
    for (std::size_t k = 0; k < 4; ++k) {
      neighbours[quad[k]].push_back(quad[(k + 1) % 4]);
      neighbours[quad[(k + 1) % 4]].push_back(quad[k]);
    }
  std::vector<Eigen::Triplet<double>> triplets;
  for (std::size_t v = 0; v < neighbours.size(); ++v) {
    auto& ring = neighbours[v];
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    const auto row = static_cast<int>(v);
    triplets.emplace_back(row, row, 1.0);
    for (uint32_t w : ring)
      triplets.emplace_back(row, static_cast<int>(w), -1.0 / static_cast<double>(ring.size()));
  }
  const auto n = static_cast<Eigen::Index>(mesh.positions.size());
  SparseMatrix laplacian(n, n);
  laplacian.setFromTriplets(triplets.begin(), triplets.end());
  return laplacian;
}

void measureResiduals(const SampleStencils& stencils, const std::vector<glm::dvec3>& positions,
                      const std::vector<glm::dvec3>& targets, BaseFitResult& result) {
  double sumSquares = 0.0, maxDistance = 0.0;
  for (std::size_t k = 0; k < stencils.order.size(); ++k) {
    glm::dvec3 limit(0.0);
    for (std::size_t e = stencils.rowBegin[k]; e < stencils.rowBegin[k + 1]; ++e)
      limit += stencils.weight[e] * positions[static_cast<std::size_t>(stencils.vertex[e])];
    const glm::dvec3 d = limit - targets[stencils.order[k]];
    const double squared = d.x * d.x + d.y * d.y + d.z * d.z;
    sumSquares += squared;
    maxDistance = std::max(maxDistance, std::sqrt(squared));
  }
  const double diagonal = boundingBox(targets).diagonal();
  const double scale = diagonal > 0.0 ? 1.0 / diagonal : 1.0;  // one sample has no extent
  result.rmsResidual = std::sqrt(sumSquares / static_cast<double>(stencils.order.size())) * scale;
  result.maxResidual = maxDistance * scale;
}

}  // namespace

BaseFitResult fitBaseMesh(const QuadMesh& topology, const std::vector<uint32_t>& sampleFace,
                          const std::vector<glm::dvec2>& sampleUv,
                          const std::vector<glm::dvec3>& targets, const BaseFitOptions& options) {
  CUBIST_ASSERT(!topology.quads.empty() && !topology.positions.empty(), "empty base topology");
  CUBIST_ASSERT(sampleFace.size() == sampleUv.size() && sampleFace.size() == targets.size(),
                "sample arrays differ in length");
  CUBIST_ASSERT(!sampleFace.empty(), "no samples to fit");
  CUBIST_ASSERT(options.smoothness >= 0.0, "negative smoothness");
  CUBIST_ASSERT(options.isolationLevel >= 1 && options.isolationLevel <= 10, "isolation level out of range");
  for (const auto& quad : topology.quads)
    for (uint32_t v : quad) CUBIST_ASSERT(v < topology.positions.size(), "quad vertex out of range");
  for (std::size_t i = 0; i < sampleFace.size(); ++i) {
    CUBIST_ASSERT(sampleFace[i] < topology.quads.size(), "sample face out of range");
    CUBIST_ASSERT(sampleUv[i].x >= 0.0 && sampleUv[i].x <= 1.0 && sampleUv[i].y >= 0.0 &&
                      sampleUv[i].y <= 1.0,
                  "sample (u, v) outside [0, 1]^2");
  }

  const std::unique_ptr<Far::TopologyRefiner> refiner = adaptiveRefiner(topology, options.isolationLevel);
  const SampleStencils stencils =
      limitStencils(*refiner, options.isolationLevel, topology.quads.size(), sampleFace, sampleUv);
  NormalEquations equations = normalEquations(stencils, targets, topology.positions.size());

  SparseMatrix system = equations.AtA;
  if (options.smoothness > 0.0) {
    const SparseMatrix laplacian = uniformLaplacian(topology);
    const SparseMatrix fairness = SparseMatrix(laplacian.transpose()) * laplacian;
    const double lambda = options.smoothness * equations.AtA.diagonal().sum() / fairness.diagonal().sum();
    system += lambda * fairness;
  }
  Eigen::SimplicialLDLT<SparseMatrix> solver(system);
  // The system is positive semi-definite, so a rank deficiency shows as a pivot of D that is
  // rounding noise (rarely exactly zero, which is all that info() reports).
  CUBIST_ASSERT(solver.info() == Eigen::Success &&
                    solver.vectorD().minCoeff() > 1e-12 * solver.vectorD().maxCoeff(),
                "base fit normal equations are singular (too few samples for smoothness 0)");
  const Eigen::MatrixX3d x = solver.solve(equations.Atb);
  CUBIST_ASSERT(solver.info() == Eigen::Success && x.allFinite(), "base fit solve failed");

  BaseFitResult result;
  result.base.quads = topology.quads;
  result.base.positions.resize(topology.positions.size());
  for (std::size_t v = 0; v < result.base.positions.size(); ++v) {
    const auto row = static_cast<Eigen::Index>(v);
    result.base.positions[v] = glm::dvec3(x(row, 0), x(row, 1), x(row, 2));
  }
  result.samples = sampleFace.size();
  measureResiduals(stencils, result.base.positions, targets, result);
  return result;
}

}  // namespace cubist
