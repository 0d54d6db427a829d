// cubist-paint: a paint script applied to an asset, and the paint exported as an atlas image
// with a UV'd mesh (docs/painting.md). Errors are one line and exit 1, with no output written.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"
#include "cubist/paint/paint_canvas.h"
#include "cubist/paint/paint_export.h"
#include "cubist/paint/paint_script.h"
#include "cubist/paint/polycube_link.h"

namespace {

struct CommandLine {
  std::filesystem::path asset, script, polycube, output, atlas, mesh;
  std::string meshKind = "dense";
  uint32_t segments = cubist::paint::PaintMeshOptions{}.segments;
};

int run(const CommandLine& c) {
  using namespace cubist;
  // Outputs are checked before anything is painted or written, so a bad name leaves nothing.
  if (!c.atlas.empty() && c.atlas.extension() != ".png" && c.atlas.extension() != ".exr")
    throw InputError(c.atlas.string() + ": the atlas is written as .png or .exr");
  if (!c.mesh.empty() && c.mesh.extension() != ".obj" && c.mesh.extension() != ".gltf")
    throw InputError(c.mesh.string() + ": the painted mesh is written as .obj or .gltf");
  if (!c.mesh.empty() && c.atlas.empty()) throw InputError("--mesh needs --atlas, the image its material names");
  Asset asset = readAsset(c.asset);
  if (!c.polycube.empty()) paint::attachPolycube(asset, c.polycube, c.asset.string());
  if (!c.script.empty()) {
    const paint::PaintScript script = paint::readPaintScript(c.script);
    paint::PaintCanvas canvas(asset, script.resolution);
    const paint::ScriptResult result = paint::runPaintScript(script, asset, canvas, c.script.string());
    AssetPaint painted = canvas.toAssetPaint();
    const bool any = std::any_of(painted.faceOffset.begin(), painted.faceOffset.end(),
                                 [](uint32_t offset) { return offset != paint_sampling::kCubistNoPaint; });
    const auto stored = std::count_if(painted.faceOffset.begin(), painted.faceOffset.end(),
                                      [](uint32_t offset) { return offset != paint_sampling::kCubistNoPaint; });
    std::printf("paint: %ld of %zu faces stored, %zu bytes\n", long(stored), painted.faceOffset.size(),
                4 * (painted.texels.size() + painted.faceOffset.size() + 2));
    if (any || asset.paint) asset.paint = std::move(painted);  // weight strokes alone add no paint chunk
    std::printf("painted %u stamps, %u texel changes, resolution %u\n", result.stamps, result.texels, canvas.resolution());
    for (const paint::SurfaceHit& hit : result.rayHits)
      std::printf("ray hit: face %u u %.6f v %.6f\n", hit.face, double(hit.u), double(hit.v));
  }
  if ((!c.atlas.empty() || !c.mesh.empty()) && !asset.paint)
    throw InputError(c.asset.string() + ": has no paint to export; give a --script to paint it first");
  if (!c.output.empty()) writeAsset(c.output, asset);
  if (!c.atlas.empty()) {
    const paint::PaintAtlas atlas = paint::makePaintAtlas(*asset.paint, uint32_t(asset.base.quads.size()));
    paint::writePaintAtlas(c.atlas, atlas);
    if (!c.mesh.empty()) {
      paint::PaintMeshOptions options;
      options.mesh = c.meshKind == "base" ? paint::ExportMesh::Base : paint::ExportMesh::Dense;
      options.segments = c.segments;
      paint::writePaintedMesh(c.mesh, asset, atlas, c.atlas, options);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cubist-paint: paint an asset from a script, and export its paint"};
  CommandLine c;
  app.add_option("asset", c.asset, "the .cubist asset to paint or export")->required()->check(CLI::ExistingFile);
  app.add_option("--script", c.script, "a paint script (docs/paint-script-format.md)")->check(CLI::ExistingFile);
  app.add_option("--polycube", c.polycube, "the polycube the asset was baked from: painting on P needs it once")
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", c.output, "the painted asset to write");
  app.add_option("--atlas", c.atlas, "the paint as an atlas image, .png or .exr");
  app.add_option("--mesh", c.mesh, "a mesh whose UVs address the atlas, .obj or .gltf");
  app.add_option("--mesh-kind", c.meshKind, "dense (the displaced surface) or base (S_0's quads)")
      ->check(CLI::IsMember({"dense", "base"}));
  app.add_option("--segments", c.segments, "segments a base-face side of the dense mesh")->check(CLI::Range(1, 256));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::fprintf(stderr, "cubist-paint: error: %s (see --help)\n", error.what());
    return 1;
  }
  try {
    return run(c);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "cubist-paint: error: %s\n", error.what());
    return 1;
  }
}
