// ACC against the exact Catmull-Clark limit of the base mesh (dense_export.h), through
// OpenSubdiv's feature-adaptive patch table with Gregory end caps, in double.
#include <cmath>
#include <memory>

#include <glm/geometric.hpp>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include "cubist/baker/displacement/displacement_metrics.h"
#include "cubist/baker/common/catmark_refiner.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

struct OsdPoint {
  glm::dvec3 p{0.0};
  void Clear(void* = nullptr) { p = glm::dvec3(0.0); }
  void AddWithWeight(const OsdPoint& src, double weight) { p += weight * src.p; }
};

}  // namespace

AccLimitDistance measureAccToLimit(const QuadMesh& base, const AccPatches& patches, int samplesPerSide) {
  CUBIST_ASSERT(samplesPerSide >= 2, "at least the corners");
  const std::unique_ptr<Far::TopologyRefiner> refiner = detail::catmarkRefiner(base);
  Far::PatchTableFactory::Options options(6);
  options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  options.SetPatchPrecision<double>();
  refiner->RefineAdaptive(options.GetRefineAdaptiveOptions());
  const std::unique_ptr<Far::PatchTable> table(Far::PatchTableFactory::Create(*refiner, options));
  const auto local = std::size_t(table->GetNumLocalPoints());
  std::vector<OsdPoint> values(std::size_t(refiner->GetNumVerticesTotal()) + local);
  for (std::size_t i = 0; i < base.positions.size(); ++i) values[i].p = base.positions[i];
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  OsdPoint* src = values.data();
  for (int level = 1; level <= refiner->GetMaxLevel(); ++level) {
    OsdPoint* dst = src + refiner->GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  if (local > 0) {
    const std::size_t refined = values.size() - local;
    table->GetLocalPointStencilTable<double>()->UpdateValues(values.data(), values.data() + refined);
  }
  const Far::PatchMap map(*table);

  std::vector<glm::dvec3> limit;
  AccLimitDistance result;
  double sum2 = 0.0;
  for (uint32_t f = 0; f < base.quads.size(); ++f)
    for (int j = 0; j < samplesPerSide; ++j)
      for (int i = 0; i < samplesPerSide; ++i) {
        const double u = double(i) / (samplesPerSide - 1), v = double(j) / (samplesPerSide - 1);
        const auto* handle = map.FindPatch(int(f), u, v);
        CUBIST_ASSERT(handle != nullptr, "OpenSubdiv has a patch for every base face");
        double w[20], wu[20], wv[20];
        table->EvaluateBasis(*handle, u, v, w, wu, wv);
        const auto cvs = table->GetPatchVertices(*handle);
        glm::dvec3 exact(0.0);
        for (int k = 0; k < cvs.size(); ++k) exact += w[k] * values[std::size_t(cvs[k])].p;
        const glm::dvec3 acc(evaluate(patches, f, float(u), float(v)).position);
        const double d = glm::distance(exact, acc);
        result.max = std::max(result.max, d);
        sum2 += d * d;
        limit.push_back(exact);
        ++result.samples;
      }
  const double diagonal = boundingBox(limit).diagonal();
  result.max /= diagonal;
  result.rms = std::sqrt(sum2 / double(result.samples)) / diagonal;
  return result;
}

}  // namespace cubist
