#pragma once
// cubist-edit: the window, its modes and its panel (docs/editor.md).
#include <filesystem>
#include <optional>

#include "cubist/baker/pipeline/bake_settings.h"
#include "cubist/runtime/view.h"

namespace cubist::editor {

// What the mouse's left button does on M and P. Paint works on the baked asset instead
// (paint_mode.h): its M in the left pane, the slider's surface (M, P or a morph) in the right.
enum class EditorMode { Sketch, Move, ControlPoints, Paint };

struct EditorOptions {
  // The mesh, the polycube (none: the automatic one) and the bake's settings (levels, ...), for
  // the live segmentation and for the Bake action alike.
  BakeSettings settings;
  std::optional<std::filesystem::path> strokesPath;  // the sketch to open
  // Where Save (Ctrl+S) writes strokes.json: --save, else --strokes, else edited.strokes.json
  // in the output folder.
  std::optional<std::filesystem::path> savePath;
  // Where the Bake action (B) writes edited.cubist and edited.report.json, the Paint mode's
  // export (E) painted.cubist, paint.png, paint.exr, painted.obj and painted.gltf, and replays
  // their screenshots.
  std::filesystem::path outputDir = ".";
  // The asset the Paint mode paints until a bake replaces it (--asset); without PCUB it takes
  // P's points from settings.polycubePath.
  std::optional<std::filesystem::path> assetPath;
  std::optional<std::filesystem::path> replay;
  bool printFrameTimes = false;  // every frame's time on stdout (replays print a summary anyway)
  runtime::GpuOptions gpu;
  int width = 1280, height = 720;
};

// Runs the editor until its window closes or its replay ends. Returns the exit code.
int runEditor(const EditorOptions& options);

}  // namespace cubist::editor
