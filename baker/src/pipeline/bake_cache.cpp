// The record a build cache keys a bake on (bake_cache.h).
#include "cubist/baker/pipeline/bake_cache.h"

#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "cubist/baker/pipeline/bake_inputs.h"
#include "cubist/engine/error.h"
#include "cubist/engine/version.h"

namespace cubist {

using nlohmann::json;

namespace {

const char* modeName(BakeMode mode) {
  switch (mode) {
    case BakeMode::Asset: return "asset";
    case BakeMode::CheckInputs: return "check-inputs";
    case BakeMode::PolycubeOnly: return "polycube-only";
  }
  return "asset";
}

// contentHash() of a file that must be there: an unreadable input must not hash as empty.
std::string inputHash(const BakeInputFile& input) {
  std::ifstream in(input.path, std::ios::binary);
  if (!in)
    throw InputError(input.path.string() + ": cannot read the " + input.role + " file; check the path");
  return textHash(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
}

}  // namespace

std::vector<BakeInputFile> bakeInputFiles(const BakeSettings& s) {
  std::vector<BakeInputFile> files = {{"mesh", "", s.meshPath}};
  if (s.polycubePath) files.push_back({"polycube", "", *s.polycubePath});
  if (s.strokesPath) files.push_back({"strokes", "", *s.strokesPath});
  for (const MorphInput& m : s.morphTargets) {
    const std::string name = morphTargetName(m);
    files.push_back({"morph_mesh", name, m.meshPath});
    if (m.strokesPath) files.push_back({"morph_strokes", name, *m.strokesPath});
    if (m.weightsPath) files.push_back({"morph_weights", name, *m.weightsPath});
  }
  return files;
}

json bakeOptions(const BakeSettings& s) {
  json options = {
      {"mode", modeName(s.mode)},
      {"fill_holes", s.fillHoles},
      {"largest_component", s.largestComponent},
      {"repair", s.repair},
      {"snap_tolerance", s.snapToleranceFraction},
      {"levels", s.levels},
      {"tile_size", s.tileSize ? json(*s.tileSize) : json(nullptr)},
      {"max_error", s.maxError},
      {"displacement", s.displacement == DisplacementKind::AlongNormal ? "normal" : "vector"},
      {"heat_maps", s.heatMaps},
      {"ablations", {{"relax", s.ablations.relax}, {"capture", s.ablations.capture}, {"chart_repair", s.ablations.chartRepair}}},
      {"polycube", s.polycubePath ? "file" : "automatic"}};
  // The automatic polycube's settings matter only where the bake makes one.
  if (!s.polycubePath) {
    const AutomaticPolycubeSettings& a = s.automatic;
    options["automatic"] = {
        {"base_faces", a.baseFaces},
        {"max_corners", a.maxCorners},
        {"align", a.alignment == PolycubeAlignment::PrincipalAxes ? "pca" : "none"},
        {"simplify", a.simplify},
        {"thin_part_columns", a.thinPartColumns},
        {"simplify_tolerance", a.simplifyTolerance},
        {"simplified_map_bar",
         {{"max_angle", a.simplifiedMapBar.maxAngle},
          {"max_area", a.simplifiedMapBar.maxArea},
          {"max_hausdorff", a.simplifiedMapBar.maxHausdorff}}},
        {"coarse_map_bar",
         {{"max_angle", a.coarseMapBar.maxAngle},
          {"max_area", a.coarseMapBar.maxArea},
          {"max_hausdorff", a.coarseMapBar.maxHausdorff}}}};
  }
  // A target's name (its mesh's file stem) is stored in the asset: it is a setting, not a path.
  json targets = json::array();
  for (const MorphInput& m : s.morphTargets) targets.push_back(morphTargetName(m));
  options["morph_targets"] = targets;
  return options;
}

json bakeCacheRecord(const BakeSettings& settings) {
  const json options = bakeOptions(settings);
  // nlohmann's objects keep their keys sorted, so dump() is one canonical text.
  const std::string optionsHash = textHash(options.dump());
  json inputs = json::array(), keyed = json::array();
  for (const BakeInputFile& file : bakeInputFiles(settings)) {
    const std::string hash = inputHash(file);
    json entry = {{"role", file.role}, {"path", file.path.string()}, {"content_hash", hash}};
    if (!file.target.empty()) entry["target"] = file.target;
    inputs.push_back(entry);
    keyed.push_back({file.role, file.target, hash});
  }
  const json key = {{"cubist_version", kCubistVersion}, {"options_hash", optionsHash}, {"inputs", keyed}};
  return {{"cubist_version", kCubistVersion},
          {"inputs", inputs},
          {"options", options},
          {"options_hash", optionsHash},
          {"key", textHash(key.dump())}};
}

}  // namespace cubist
