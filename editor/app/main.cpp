// cubist-edit: sketch strokes on a mesh and its polycube with live segmentation, save
// strokes.json, bake (docs/editor.md). --replay runs a recorded session (docs/editor-replay-format.md).
#include <iostream>

#include <CLI/CLI.hpp>

#include "cubist/editor/editor_app.h"
#include "cubist/engine/error.h"

int main(int argc, char** argv) {
  cubist::editor::EditorOptions options;
  std::string mesh, polycube, strokes, save, replay, asset, output = ".";
  bool validate = false;
  CLI::App app{"cubist-edit: sketch the strokes of a polycube map with live segmentation"};
  app.add_option("--mesh", mesh, "the mesh M (OBJ, OFF, PLY, STL)")->required()->check(CLI::ExistingFile);
  app.add_option("--polycube", polycube, "the polycube P (polycube.json); without it, the automatic one")
      ->check(CLI::ExistingFile);
  app.add_option("--strokes", strokes, "a strokes.json to open")->check(CLI::ExistingFile);
  app.add_option("--asset", asset, "a baked .cubist for the Paint mode (N) until Bake makes one; one without "
                                   "polycube points takes them from --polycube")
      ->check(CLI::ExistingFile);
  app.add_option("--save", save, "where Save (Ctrl+S) writes strokes.json (default: --strokes, else "
                                 "OUTPUT/edited.strokes.json)");
  app.add_option("-o,--output-dir", output, "where Bake writes edited.cubist and edited.report.json, and a replay "
                                            "its screenshots (default: .)");
  app.add_option("--levels", options.settings.levels, "the bake's and the live segmentation's --levels")
      ->check(CLI::Range(1, cubist::kMaxLevels));
  app.add_option("--replay", replay, "run the input events of this replay file, then exit")->check(CLI::ExistingFile);
  app.add_flag("--frame-times", options.printFrameTimes, "print every frame's time (a replay prints a summary)");
  app.add_option("--device", options.gpu.device, "the Vulkan device: an index or a name substring");
  app.add_option("--width", options.width, "window width")->check(CLI::Range(400, 8192));
  app.add_option("--height", options.height, "window height")->check(CLI::Range(300, 8192));
  app.add_flag("--validate", validate, "Vulkan validation layers on (messages go to stderr; any fails the run)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "cubist-edit: error: " << e.what() << " (see --help)\n";
    return 1;
  }
  options.settings.meshPath = mesh;
  if (!polycube.empty()) options.settings.polycubePath = polycube;
  if (!strokes.empty()) options.strokesPath = strokes;
  if (!save.empty()) options.savePath = save;
  if (!replay.empty()) options.replay = replay;
  if (!asset.empty()) options.assetPath = asset;
  options.outputDir = output;
  cubist::runtime::ValidationLog log;
  options.gpu.validation = validate;
  options.gpu.log = &log;
  int status = 1;
  try {
    status = cubist::editor::runEditor(options);
  } catch (const std::exception& e) {
    std::cerr << "cubist-edit: error: " << e.what() << '\n';
  }
  if (!log.messages.empty()) {
    std::cerr << "cubist-edit: validation reported " << log.messages.size() << " message(s):\n";
    for (const std::string& message : log.messages) std::cerr << "  " << message << '\n';
    status = 1;
  }
  return status;
}
