#include "window_controls.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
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
    case ColorMode::Angle: return "angle distortion";
    case ColorMode::Area: return "area distortion";
    case ColorMode::Distance: return "distance to the input";
    case ColorMode::Paint: return "paint";
  }
  return "";
}

// 1234567 -> "1,234,567": the counts run to millions and are read at a glance.
std::string grouped(uint64_t value) {
  const std::string digits = std::to_string(value);
  std::string text;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) text.push_back(',');
    text.push_back(digits[i]);
  }
  return text;
}

std::string tessellationLine(const TessOptions& tess) {
  const char* spacing = tess.spacing == TessSpacing::Equal ? "equal" : "fractional-odd";
  char text[120];
  if (tess.uniformLevel)
    std::snprintf(text, sizeof(text), "tessellation: level %.0f (%s)",
                  static_cast<double>(*tess.uniformLevel), spacing);
  else
    std::snprintf(text, sizeof(text), "tessellation: %.1f px/edge (%s)",
                  static_cast<double>(tess.pixelsPerSegment), spacing);
  return text;
}

// Says when the flag is on but the renderer does not cull (see PatchRenderer::record).
std::string cullingLine(const Controls& c) {
  if (!c.tess.cull) return "culling: off";
  if (!c.canCull) return "culling: on (asset has no bounds)";
  if (c.morphWeights != glm::vec4(0.0f)) return "culling: on (paused: morph blend)";
  return "culling: on";
}

}  // namespace

std::vector<std::string> legendLines(const HeatLegend& legend) {
  std::string scale = legend.quantity + ", " + legend.scale + ":";
  for (const HeatLegend::Tick& t : legend.ticks) scale += " " + t.label;
  char text[160];
  std::snprintf(text, sizeof(text), "  this asset: %.4g to %.4g", legend.assetLowest, legend.assetLargest);
  return {"heat map: " + scale, text};
}

void applyKey(Controls& c, ControlKey key) {
  switch (key) {
    case ControlKey::Wireframe: c.wireframe = !c.wireframe; break;
    case ControlKey::NextColor:
      // The next colouring the asset has: heat maps and paint only where it holds them.
      do {
        c.color = static_cast<ColorMode>((static_cast<int>(c.color) + 1) % kColorModes);
      } while ((isHeatColor(c.color) && !c.hasHeatMaps) || (c.color == ColorMode::Paint && !c.hasPaint));
      break;
    case ControlKey::NextHeatMap:
      if (!c.hasHeatMaps) break;
      c.color = c.color == ColorMode::Angle  ? ColorMode::Area
                : c.color == ColorMode::Area ? ColorMode::Distance
                                             : ColorMode::Angle;
      break;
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
    case ControlKey::Culling: c.tess.cull = !c.tess.cull; break;
    case ControlKey::Statistics: c.statistics = !c.statistics; break;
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

std::vector<std::string> statisticsLines(const Controls& c, const FrameStats* stats) {
  std::vector<std::string> lines;
  if (!stats) {
    lines.push_back("statistics: waiting for the first frame");
    return lines;
  }
  char text[120];
  if (stats->frameSeconds > 0.0) {
    std::snprintf(text, sizeof(text), "frame: %.2f ms, %.1f fps", stats->frameSeconds * 1e3, 1.0 / stats->frameSeconds);
    lines.push_back(text);
  }
  if (c.base) {
    lines.push_back("base mesh (no patches drawn)");
  } else {
    lines.push_back("patches: " + grouped(stats->regularPatches + stats->gregoryPatches) + " (" +
                    grouped(stats->regularPatches) + " Regular, " + grouped(stats->gregoryPatches) + " Gregory)");
    if (c.color == ColorMode::Irregular) {
      std::snprintf(text, sizeof(text), "  Regular share: %.0f%%", 100.0 * stats->regularShare());
      lines.push_back(text);
    }
    if (stats->farFieldLevel > 0)
      lines.push_back("  far field: the uniform surface at level " + std::to_string(stats->farFieldLevel));
    else
      lines.push_back("  drawn " + grouped(stats->patchesDrawn()) + ", culled " + grouped(stats->patchesCulled));
  }
  if (stats->deviceCounts) {
    if (!c.base) lines.push_back("evaluated vertices: " + grouped(stats->evaluatedVertices));
    // The query counts every primitive that reaches clipping: with the wireframe on, also its
    // pass's lines (base mesh) or triangles drawn a second time as lines (ACC).
    if (c.wireframe)
      lines.push_back("primitives: " + grouped(stats->triangles) + " (wireframe too)");
    else
      lines.push_back("triangles: " + grouped(stats->triangles));
  } else {
    lines.push_back("device counts: none (no queries)");
  }
  lines.push_back("draw calls: " + grouped(stats->drawCalls));
  std::snprintf(text, sizeof(text), "device memory: %.2f MiB", static_cast<double>(stats->deviceBytes) / (1024.0 * 1024.0));
  lines.push_back(text);
  if (!c.base) {
    lines.push_back(tessellationLine(c.tess));
    lines.push_back(cullingLine(c));
    for (std::size_t m = 0; m < c.legends.size(); ++m)
      if (static_cast<int>(c.color) == static_cast<int>(ColorMode::Angle) + static_cast<int>(m))
        for (std::string& line : legendLines(c.legends[m])) lines.push_back(std::move(line));
  }
  return lines;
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
