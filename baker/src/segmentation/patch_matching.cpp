// Pairing M's patches with P's: a patch on each surface is bounded by the same cycle of
// samples and cut edges, or the two segmentations differ and the user is told where.
#include <map>
#include <set>

#include "cubist/baker/segmentation/segmentation_graph.h"

namespace cubist {
namespace {

using detail::CutEdge;

std::vector<uint32_t> signature(const Patch& patch) {
  std::vector<uint32_t> s;
  for (std::size_t j = 0; j < patch.anchorSamples.size(); ++j) {
    s.push_back(2 * patch.anchorSamples[j]);
    s.push_back(2 * patch.boundaryCutEdges[j] + 1);
  }
  return s;
}

std::string strokesAround(const Patch& patch, const std::vector<CutEdge>& edges,
                          const std::vector<StrokePaths>& strokes,
                          const std::vector<std::string>& sampleStroke) {
  std::set<std::string> names;
  for (uint32_t e : patch.allCutEdges)
    if (edges[e].stroke >= 0) names.insert(strokes[std::size_t(edges[e].stroke)].name);
  if (names.empty())
    for (uint32_t s : patch.anchorSamples) names.insert(sampleStroke[s]);
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "'" : ", '") + name + "'";
  return text.empty() ? "(none)" : text;
}

}  // namespace

std::string describePatch(const Patch& patch) {
  if (patch.boundaryLoops == 0) return "a closed surface with no cut";
  if (patch.isDisc()) return "a disc";
  if (patch.boundaryLoops == 2 && patch.eulerCharacteristic == 0) return "an annulus";
  return "a region with " + std::to_string(patch.boundaryLoops) +
         " boundaries and Euler characteristic " + std::to_string(patch.eulerCharacteristic);
}

std::string matchPatches(Segmentation& result, const std::vector<CutEdge>& edges,
                         const std::vector<StrokePaths>& strokes) {
  const auto around = [&](const Patch& p) {
    return "the region bounded by strokes " + strokesAround(p, edges, strokes, result.sampleStroke);
  };
  const char* advice = "; add a stroke there, or move the strokes so both surfaces are cut alike";

  std::map<std::pair<uint32_t, uint32_t>, uint32_t> polycubePatchOf;
  for (uint32_t p = 0; p < result.polycubePatches.size(); ++p) {
    const Patch& patch = result.polycubePatches[p];
    if (!patch.isDisc()) return around(patch) + " is " + describePatch(patch) + " on the polycube" + advice;
    for (std::size_t j = 0; j < patch.anchorSamples.size(); ++j)
      polycubePatchOf[{patch.anchorSamples[j], patch.boundaryCutEdges[j]}] = p;
  }

  std::vector<Patch> paired;
  std::vector<uint32_t> newIndexOfPolycubePatch(result.polycubePatches.size(), kNone);
  for (const Patch& patch : result.meshPatches) {
    if (!patch.isDisc()) return around(patch) + " is " + describePatch(patch) + " on the mesh" + advice;
    const auto it = polycubePatchOf.find({patch.anchorSamples[0], patch.boundaryCutEdges[0]});
    if (it == polycubePatchOf.end())
      return around(patch) + " has no counterpart on the polycube" + advice;
    const Patch& other = result.polycubePatches[it->second];
    if (!detail::sameCycle(signature(patch), signature(other)))
      return around(patch) + " meets its samples in a different order on the polycube" + advice;
    if (newIndexOfPolycubePatch[it->second] != kNone)
      return around(patch) + " is split differently on the two surfaces" + advice;
    newIndexOfPolycubePatch[it->second] = uint32_t(paired.size());
    paired.push_back(other);
  }
  if (paired.size() != result.polycubePatches.size())
    return "the polycube is cut into " + std::to_string(result.polycubePatches.size()) +
           " regions but the mesh into " + std::to_string(paired.size()) + advice;
  result.polycubePatches = std::move(paired);
  for (uint32_t& p : result.polycubeTrianglePatch) p = newIndexOfPolycubePatch[p];
  return {};
}

std::vector<uint32_t> matchingPolycubePatches(const Segmentation& result) {
  std::vector<uint32_t> match(result.meshPatches.size(), kNone);
  if (result.inconsistency.empty()) {
    for (uint32_t p = 0; p < match.size(); ++p) match[p] = p;
    return match;
  }
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> polycubePatchOf;
  for (uint32_t p = 0; p < result.polycubePatches.size(); ++p) {
    const Patch& patch = result.polycubePatches[p];
    if (!patch.isDisc()) continue;
    for (std::size_t j = 0; j < patch.anchorSamples.size(); ++j)
      polycubePatchOf[{patch.anchorSamples[j], patch.boundaryCutEdges[j]}] = p;
  }
  std::vector<int> claims(result.polycubePatches.size(), 0);
  for (uint32_t m = 0; m < result.meshPatches.size(); ++m) {
    const Patch& patch = result.meshPatches[m];
    if (!patch.isDisc() || patch.anchorSamples.empty()) continue;
    const auto it = polycubePatchOf.find({patch.anchorSamples[0], patch.boundaryCutEdges[0]});
    if (it == polycubePatchOf.end() || !detail::sameCycle(signature(patch), signature(result.polycubePatches[it->second])))
      continue;
    match[m] = it->second;
    ++claims[it->second];
  }
  // A patch of P that two of M's claim is split differently on the two surfaces: neither matches.
  for (uint32_t& p : match)
    if (p != kNone && claims[p] > 1) p = kNone;
  return match;
}

}  // namespace cubist
