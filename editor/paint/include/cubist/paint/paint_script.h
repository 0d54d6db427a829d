#pragma once
// Painting without the editor (docs/paint-script-format.md): a JSON list of strokes, each a
// surface choice, a brush and a path of points, applied to an asset by the library the editor's
// Paint mode uses. cubist-paint and the tests run it end to end.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cubist/engine/asset.h"
#include "cubist/paint/paint_canvas.h"
#include "cubist/paint/paint_surface.h"

namespace cubist::paint {

inline constexpr int kPaintScriptVersion = 1;

// Where a stamp goes: a point of a face, a ray cast at the surface, or a point in space.
struct ScriptPoint {
  enum class Kind { FaceUv, Ray, Position } kind = Kind::FaceUv;
  uint32_t face = 0;
  float u = 0.5f, v = 0.5f;
  Ray ray;
  glm::vec3 position{0.0f};
};

struct ScriptStroke {
  SurfaceChoice surface;
  BrushSettings brush;
  // "weights_of": the stroke paints this morph target's per-texel weights towards `weight`
  // (weight_painting.h) instead of colour.
  std::string weightsOf;
  float weight = 0.0f;
  std::vector<ScriptPoint> points;  // the first is stamped, each next one dragged to
};

struct PaintScript {
  uint32_t resolution = kDefaultPaintResolution;  // for an asset that has no paint yet
  std::vector<glm::ivec3> hiddenCells;
  std::vector<ScriptStroke> strokes;
};

// Throws InputError naming `source`, the stroke and the field for anything malformed.
PaintScript parsePaintScript(std::string_view json, const std::string& source);
PaintScript readPaintScript(const std::filesystem::path& path);

struct ScriptResult {
  uint32_t stamps = 0;
  uint32_t texels = 0;  // texel changes over all stamps
  std::vector<SurfaceHit> rayHits;  // per Ray point, in script order
};

// Paints the script's colour strokes into `canvas` and its weight strokes into `asset`'s morph
// targets. Throws InputError (naming `source` and the stroke and point) when a face is out of
// range, a ray misses the surface or a stroke names a target the asset lacks.
ScriptResult runPaintScript(const PaintScript& script, Asset& asset, PaintCanvas& canvas, const std::string& source);

}  // namespace cubist::paint
