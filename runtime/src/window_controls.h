#pragma once
// What the viewer window's input changes, and how each key changes it: kept apart from GLFW
// so that the key handling and the title can be tested without a display.
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "cubist/engine/asset.h"
#include "cubist/runtime/view.h"

namespace cubist::runtime {

struct Controls {
  float azimuth = 0.0f;
  float elevation = 0.0f;
  float distance = 1.0f;
  float minDistance = 0.0f;
  bool wireframe = false;
  ColorMode color = ColorMode::Shaded;
  bool base = false;
  bool canTessellate = true;
  bool displacement = true;
  bool hasDisplacement = false;
  float displacementScale = 1.0f;
  TessOptions tess;  // tess.cull: the K key
  // The asset's patches have the bounds culling tests (older bakes have none).
  bool canCull = false;
  // The statistics overlay (the S key).
  bool statistics = true;
  // The asset has heat maps: C also offers them, H steps through them; their legends (angle,
  // area, distance) for the overlay.
  bool hasHeatMaps = false;
  std::vector<HeatLegend> legends;
  // The asset has paint (chunk PANT): C also offers it.
  bool hasPaint = false;
  // Morph targets the window can blend (every target of the asset, up to four): the keys
  // 1-4 pick one, [ and ] lower and raise its weight.
  std::vector<std::string> morphNames;
  glm::vec4 morphWeights{0.0f};
  int activeMorph = 0;
  bool dragging = false;
  bool resized = false;
  double lastX = 0.0;
  double lastY = 0.0;
};

enum class ControlKey {
  Wireframe, NextColor, BaseMesh, Displacement, Finer, Coarser,
  MorphTarget1, MorphTarget2, MorphTarget3, MorphTarget4, MorphLess, MorphMore,
  Culling, Statistics, NextHeatMap
};

inline constexpr float kMorphWeightStep = 0.1f;

void applyKey(Controls& controls, ControlKey key);

// The overlay's lines for a heat colouring: the scale's ticks, and the asset's range.
std::vector<std::string> legendLines(const HeatLegend& legend);

// "cubist-view - ACC level 8, shaded, displaced - 12.3 ms", with the morph weights when the
// asset has targets (the picked one marked).
std::string windowTitle(const Controls& controls, double milliseconds);

// The statistics overlay's lines: frame time and rate, the patches (Regular / Gregory, drawn,
// culled), the device's counts, draw calls, device memory, the tessellation and culling.
// `stats` is the last frame whose counts were read back (none before the first one).
std::vector<std::string> statisticsLines(const Controls& controls, const FrameStats* stats);

// --morph's targets first (with their weights), then the asset's other targets at weight 0,
// so that the window can blend every target; at most CUBIST_MAX_MORPH_TARGETS.
std::vector<MorphWeight> windowMorphTargets(const Asset& asset, const std::vector<MorphWeight>& given);

}  // namespace cubist::runtime
