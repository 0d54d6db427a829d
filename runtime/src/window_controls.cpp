#include "window_controls.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cubist/shaders/patch_interface.h"

namespace cubist::runtime {
namespace {

const char* colorName(ColorMode mode) {
  switch (mode) {
    case ColorMode::Shaded: return "shaded";
    case ColorMode::Patches: return "patches";
    case ColorMode::Irregular: return "irregular";
    case ColorMode::Normals: return "normals";
  }
  return "";
}

}  // namespace

void applyKey(Controls& c, ControlKey key) {
  switch (key) {
    case ControlKey::Wireframe: c.wireframe = !c.wireframe; break;
    case ControlKey::NextColor: c.color = static_cast<ColorMode>((static_cast<int>(c.color) + 1) % 4); break;
    case ControlKey::BaseMesh:
      if (c.canTessellate) c.base = !c.base;
      break;
    case ControlKey::Displacement:
      if (c.hasDisplacement) c.displacement = !c.displacement;
      break;
    case ControlKey::Finer:
    case ControlKey::Coarser: {
      const bool finer = key == ControlKey::Finer;
      if (c.tess.uniformLevel)
        c.tess.uniformLevel = std::clamp(*c.tess.uniformLevel + (finer ? 1.0f : -1.0f), 1.0f, 64.0f);
      else
        c.tess.pixelsPerSegment = std::clamp(c.tess.pixelsPerSegment * (finer ? 0.8f : 1.25f), 1.0f, 400.0f);
      break;
    }
    case ControlKey::MorphTarget1:
    case ControlKey::MorphTarget2:
    case ControlKey::MorphTarget3:
    case ControlKey::MorphTarget4: {
      const int target = static_cast<int>(key) - static_cast<int>(ControlKey::MorphTarget1);
      if (target < static_cast<int>(c.morphNames.size())) c.activeMorph = target;
      break;
    }
    case ControlKey::MorphLess:
    case ControlKey::MorphMore: {
      if (c.morphNames.empty()) break;
      const float step = key == ControlKey::MorphMore ? kMorphWeightStep : -kMorphWeightStep;
      float& w = c.morphWeights[c.activeMorph];
      // Rounded to the step so that repeated presses land on 0.5 and 1 exactly.
      w = std::clamp(std::round((w + step) / kMorphWeightStep) * kMorphWeightStep, 0.0f, 1.0f);
      break;
    }
  }
}

std::string windowTitle(const Controls& c, double milliseconds) {
  char text[200];
  const char* displaced = !c.hasDisplacement ? "" : c.displacement ? ", displaced" : ", no displacement";
  if (c.base)
    std::snprintf(text, sizeof(text), "cubist-view - base mesh, %s", colorName(c.color));
  else if (c.tess.uniformLevel)
    std::snprintf(text, sizeof(text), "cubist-view - ACC level %.0f, %s%s", static_cast<double>(*c.tess.uniformLevel),
                  colorName(c.color), displaced);
  else
    std::snprintf(text, sizeof(text), "cubist-view - ACC %.1f px/segment, %s%s",
                  static_cast<double>(c.tess.pixelsPerSegment), colorName(c.color), displaced);
  std::string title = text;
  for (std::size_t i = 0; i < c.morphNames.size(); ++i) {
    std::snprintf(text, sizeof(text), "%s %s%s=%.1f", i == 0 ? "," : "", i == std::size_t(c.activeMorph) ? "*" : "",
                  c.morphNames[i].c_str(), static_cast<double>(c.morphWeights[static_cast<int>(i)]));
    title += text;
  }
  std::snprintf(text, sizeof(text), " - %.1f ms", milliseconds);
  return title + text;
}

std::vector<MorphWeight> windowMorphTargets(const Asset& asset, const std::vector<MorphWeight>& given) {
  std::vector<MorphWeight> targets = given;
  for (const AssetMorphTarget& target : asset.morphTargets) {
    if (targets.size() >= CUBIST_MAX_MORPH_TARGETS) break;
    const bool named = std::any_of(targets.begin(), targets.end(), [&](const MorphWeight& m) { return m.name == target.name; });
    if (!named) targets.push_back({target.name, 0.0f});
  }
  return targets;
}

}  // namespace cubist::runtime
