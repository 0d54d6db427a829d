// cubist-bake --kitbash (kitbash.h): the recipe assembled into M', P' and strokes, written beside
// the asset, and baked from those files like any other input.
#include <cstdio>
#include <system_error>

#include <nlohmann/json.hpp>

#include "cubist/baker/common/obj_writer.h"
#include "cubist/baker/kitbash/kitbash.h"
#include "cubist/baker/pipeline/bake.h"
#include "cubist/engine/atomic_file.h"
#include "cubist/engine/error.h"

namespace cubist {

std::filesystem::path kitbashMeshPath(const std::filesystem::path& asset) {
  std::filesystem::path path = asset;
  return path.replace_extension(".obj");
}

void runKitbashBake(const std::filesystem::path& recipePath, BakeSettings settings) {
  if (settings.outputPath.empty()) throw InputError("--kitbash needs -o (the asset; M', P' and strokes go beside it)");
  if (settings.mode != BakeMode::Asset)
    throw InputError("--kitbash bakes an asset; leave out --check-inputs and --polycube-only");
  const KitbashRecipe recipe = readKitbashRecipe(recipePath);
  // Each part's inputs as a bake of it would check them, before any work.
  for (const KitbashPart& part : recipe.parts) {
    BakeSettings s = settings;
    s.meshPath = part.mesh;
    s.polycubePath = part.polycube;
    s.strokesPath = part.strokes;
    try {
      validateBakeSettings(s);
    } catch (const InputError& error) {
      throw InputError(recipe.path.string() + ": part '" + part.name + "': " + error.what());
    }
  }
  const std::filesystem::path meshPath = kitbashMeshPath(settings.outputPath);
  const std::filesystem::path polycubePath = automaticPolycubePath(settings.outputPath);
  const std::filesystem::path strokesPath = automaticStrokesPath(settings.outputPath);
  for (const std::filesystem::path& path : {meshPath, polycubePath, strokesPath})
    if (std::filesystem::exists(path))
      throw InputError(path.string() + " exists (it may hold your edits); the kit-bash writes it, so remove it or "
                       "choose another -o");

  WarningSink warnings(stderr);
  const KitbashResult kit = assembleKitbash(recipe, settings, KitbashOptions{}, warnings);
  const auto removeInputs = [&] {
    std::error_code ignored;
    for (const std::filesystem::path& path : {meshPath, polycubePath, strokesPath}) std::filesystem::remove(path, ignored);
  };
  try {
    writeObj(meshPath, kit.mesh);
    writeFileAtomically(polycubePath, kit.polycubeJson);
    writeFileAtomically(strokesPath, kit.strokesJson);
    settings.meshPath = meshPath;
    settings.polycubePath = polycubePath;
    settings.strokesPath = strokesPath;
    const BakeResult result = bake(settings, warnings);
    nlohmann::json report;
    if (settings.reportPath) {
      report = result.report(settings);
      report["kitbash"] = kit.report();
      report["kitbash"]["recipe"] = recipePath.filename().string();
    }
    BakeSettings assetOnly = settings;
    assetOnly.reportPath.reset();
    writeBakeOutputs(assetOnly, result);
    if (settings.reportPath) {
      try {
        writeFileAtomically(*settings.reportPath, report.dump(2) + "\n");
      } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(settings.outputPath, ignored);
        throw;
      }
    }
  } catch (...) {
    removeInputs();
    throw;
  }
}

}  // namespace cubist
