// Checks of a bake's settings that need no input to be loaded (bake_settings.h).
#include "cubist/baker/pipeline/bake_settings.h"

#include <system_error>

#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

void checkFileExists(const std::optional<std::filesystem::path>& path, const std::string& flag) {
  if (!path) return;
  std::error_code error;
  if (!std::filesystem::is_regular_file(*path, error))
    throw InputError(path->string() + ": no such file (" + flag + "); check the path");
}

// An output whose folder is missing would fail only at the end, after all the work.
void checkOutputFolder(const std::optional<std::filesystem::path>& path, const std::string& flag) {
  if (!path || path->empty()) return;
  const std::filesystem::path folder = path->parent_path().empty() ? "." : path->parent_path();
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
    throw InputError(path->string() + ": the folder " + folder.string() + " does not exist; create it or choose another " +
                     flag);
}

void checkRanges(const BakeSettings& s) {
  if (s.levels < 0 || s.levels > kMaxLevels)
    throw InputError("--levels " + std::to_string(s.levels) + " is out of range; choose 0 to " +
                     std::to_string(kMaxLevels));
  if (s.tileSize) {
    const int t = *s.tileSize;
    if (t < kMinTileSize || t > kMaxTileSize || (t & (t - 1)) != 0)
      throw InputError("--tile " + std::to_string(t) + " is not a power of two from " + std::to_string(kMinTileSize) +
                       " to " + std::to_string(kMaxTileSize) + "; choose 8, 16, 32 or 64");
  }
  if (!(s.maxError > 0.0 && s.maxError <= 0.1))
    throw InputError("--max-error must lie in (0, 0.1] (a fraction of the mesh's bounding-box diagonal)");
  if (!(s.snapToleranceFraction > 0.0))
    throw InputError("--snap-tolerance must be positive (a fraction of the mesh's bounding-box diagonal)");
  if (s.automatic.baseFaces < 6 || s.automatic.baseFaces > 100000)
    throw InputError("--base-faces " + std::to_string(s.automatic.baseFaces) + " is out of range; choose 6 to 100000");
  if (s.automatic.maxCorners < 0 || s.automatic.maxCorners > 100000)
    throw InputError("--max-corners " + std::to_string(s.automatic.maxCorners) +
                     " is out of range; choose 0 (no budget: one base face per square) to 100000");
  if (s.automatic.simplifyTolerance < 0.0 || s.automatic.simplifyTolerance > 0.5)
    throw InputError("--simplify-tolerance must lie in [0, 0.5]");
}

void checkMorphTargets(const BakeSettings& s) {
  if (s.morphTargets.empty()) return;
  if (!s.polycubePath)
    throw InputError("morph targets (a second --mesh) need a --polycube shared by all meshes; give one");
  if (s.displacement == DisplacementKind::AlongNormal)
    throw InputError("--displacement normal: morph targets (a second --mesh) need vector displacement; leave out "
                     "--displacement normal");
  if (s.morphTargets.size() > kMaxMorphTargets)
    throw InputError(std::to_string(s.morphTargets.size()) + " morph target meshes given, an asset holds at most " +
                     std::to_string(kMaxMorphTargets) + "; give fewer --mesh");
  for (std::size_t i = 0; i < s.morphTargets.size(); ++i) {
    const MorphInput& input = s.morphTargets[i];
    const std::string name = morphTargetName(input);
    if (name.empty() || name.size() > kMaxMorphTargetName)
      throw InputError(input.meshPath.string() + ": the morph target is named by the file's stem, which must be 1 to " +
                       std::to_string(kMaxMorphTargetName) + " bytes; rename the file");
    for (const char c : name)
      if (c == '=' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        throw InputError(input.meshPath.string() + ": the morph target name '" + name +
                         "' (the file's stem) holds '=' or a control character; rename the file");
    for (std::size_t k = 0; k < i; ++k)
      if (morphTargetName(s.morphTargets[k]) == name)
        throw InputError(input.meshPath.string() + ": the morph target name '" + name + "' (the file's stem) is used by " +
                         s.morphTargets[k].meshPath.string() + " too; rename one of the files");
    checkFileExists(input.meshPath, "--mesh");
    checkFileExists(input.strokesPath, "--strokes");
    checkFileExists(input.weightsPath, "--morph-weights");
  }
}

void checkAutomaticInputs(const BakeSettings& s) {
  if (s.polycubePath) {
    if (s.mode == BakeMode::PolycubeOnly)
      throw InputError("--polycube-only writes the automatic polycube; leave out --polycube");
    return;
  }
  if (s.strokesPath)
    throw InputError("--strokes needs the --polycube its strokes were drawn on; give both, or neither for an automatic "
                     "polycube");
}

void checkAutomaticOutputs(const BakeSettings& s) {
  if (s.polycubePath) return;
  if (s.mode == BakeMode::CheckInputs && s.outputPath.empty()) return;
  if (s.outputPath.empty()) throw InputError("an automatic polycube is written beside the asset; give -o");
  // Never over an artist's edits: a file there is most likely the last automatic one, edited.
  for (const std::filesystem::path& written : {automaticPolycubePath(s.outputPath), automaticStrokesPath(s.outputPath)})
    if (std::filesystem::exists(written))
      throw InputError(written.string() + " exists; bake with it (--polycube " +
                       automaticPolycubePath(s.outputPath).string() + " --strokes " +
                       automaticStrokesPath(s.outputPath).string() + "), or remove it for a new automatic polycube");
}

}  // namespace

std::filesystem::path automaticPolycubePath(const std::filesystem::path& asset) {
  return asset.parent_path() / (asset.stem().string() + ".polycube.json");
}

std::filesystem::path automaticStrokesPath(const std::filesystem::path& asset) {
  return asset.parent_path() / (asset.stem().string() + ".strokes.json");
}

std::string morphTargetName(const MorphInput& input) { return input.meshPath.stem().string(); }

void validateBakeInputs(const BakeSettings& s) {
  checkRanges(s);
  checkFileExists(s.meshPath, "--mesh");
  checkFileExists(s.polycubePath, "--polycube");
  checkFileExists(s.strokesPath, "--strokes");
  checkMorphTargets(s);
  checkAutomaticInputs(s);
}

void validateBakeSettings(const BakeSettings& s) {
  if (s.mode != BakeMode::CheckInputs && s.outputPath.empty())
    throw InputError("-o is required (or --check-inputs); see --help");
  validateBakeInputs(s);
  checkAutomaticOutputs(s);
  checkOutputFolder(s.outputPath, "-o");
  checkOutputFolder(s.reportPath, "--report");
  const ExtraOutputs& x = s.extras;
  checkOutputFolder(x.exportGrid, "--export-grid");
  checkOutputFolder(x.exportBase, "--export-base");
  checkOutputFolder(x.exportDense, "--export-dense");
  if (x.exportDense) {
    const std::string extension = x.exportDense->extension().string();
    if (extension != ".obj" && extension != ".gltf")
      throw InputError(x.exportDense->string() + ": --export-dense writes .obj or .gltf; name the file so");
  }
}

}  // namespace cubist
