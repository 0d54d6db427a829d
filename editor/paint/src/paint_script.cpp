// The paint script's reader and runner (paint_script.h, docs/paint-script-format.md).
#include "cubist/paint/paint_script.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include <glm/geometric.hpp>
#include <memory>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "cubist/engine/error.h"
#include "cubist/engine/versioned_json.h"
#include "cubist/paint/weight_painting.h"

namespace cubist::paint {
namespace {

using nlohmann::json;

struct Reader {
  const std::string& source;
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(source + ": " + where + ": " + what);
  }
  float number(const json& object, const char* key, float fallback, const std::string& where) const {
    const auto it = object.find(key);
    if (it == object.end()) return fallback;
    if (!it->is_number()) fail(where, std::string("field '") + key + "' must be a number, got " + it->dump());
    return it->get<float>();
  }
  glm::vec3 vec3(const json& value, const std::string& where, const char* key) const {
    if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() || !value[2].is_number())
      fail(where, std::string("field '") + key + "' must be an array of 3 numbers, got " + value.dump());
    return {value[0].get<float>(), value[1].get<float>(), value[2].get<float>()};
  }
};

SurfaceChoice parseSurface(const Reader& r, const json& stroke, const std::string& where) {
  SurfaceChoice choice;
  const auto it = stroke.find("surface");
  const std::string name = it == stroke.end() ? "M" : it->is_string() ? it->get<std::string>() : it->dump();
  if (name == "M") choice.kind = SurfaceKind::Model;
  else if (name == "P") choice.kind = SurfaceKind::Polycube;
  else if (name == "morph") choice.kind = SurfaceKind::Morph;
  else r.fail(where, "field 'surface' is " + name + "; give \"M\", \"P\" or \"morph\"");
  choice.morphWeight = r.number(stroke, "morph_weight", choice.morphWeight, where);
  return choice;
}

BrushSettings parseBrush(const Reader& r, const json& stroke, const std::string& where) {
  BrushSettings brush;
  const auto it = stroke.find("brush");
  if (it == stroke.end()) return brush;
  if (!it->is_object()) r.fail(where, "field 'brush' must be an object");
  brush.radius = r.number(*it, "radius", brush.radius, where + ", brush");
  brush.hardness = r.number(*it, "hardness", brush.hardness, where + ", brush");
  brush.opacity = r.number(*it, "opacity", brush.opacity, where + ", brush");
  brush.spacing = r.number(*it, "spacing", brush.spacing, where + ", brush");
  if (const auto c = it->find("color"); c != it->end()) brush.color = r.vec3(*c, where + ", brush", "color");
  try {
    checkBrush(brush);
  } catch (const InputError& e) {
    r.fail(where, e.what());
  }
  return brush;
}

ScriptPoint parsePoint(const Reader& r, const json& point, const std::string& where) {
  ScriptPoint p;
  if (!point.is_object()) r.fail(where, "a point must be an object with 'face', 'ray' or 'position'");
  if (const auto ray = point.find("ray"); ray != point.end()) {
    p.kind = ScriptPoint::Kind::Ray;
    if (!ray->is_object() || !ray->contains("origin") || !ray->contains("direction"))
      r.fail(where, "field 'ray' needs 'origin' and 'direction'");
    p.ray = {r.vec3((*ray)["origin"], where, "origin"), r.vec3((*ray)["direction"], where, "direction")};
    if (p.ray.direction == glm::vec3(0.0f)) r.fail(where, "the ray's direction is zero");
  } else if (const auto pos = point.find("position"); pos != point.end()) {
    p.kind = ScriptPoint::Kind::Position;
    p.position = r.vec3(*pos, where, "position");
  } else if (const auto face = point.find("face"); face != point.end()) {
    if (!face->is_number_unsigned()) r.fail(where, "field 'face' must be a face index, got " + face->dump());
    p.face = face->get<uint32_t>();
    p.u = r.number(point, "u", p.u, where);
    p.v = r.number(point, "v", p.v, where);
    if (!(p.u >= 0.0f && p.u <= 1.0f && p.v >= 0.0f && p.v <= 1.0f)) r.fail(where, "u and v must lie in [0, 1]");
  } else {
    r.fail(where, "a point needs 'face' (with 'u', 'v'), 'ray' or 'position'");
  }
  return p;
}

}  // namespace

PaintScript parsePaintScript(std::string_view text, const std::string& source) {
  const json root = parseVersionedJson(text, source, "cubist-paint", kPaintScriptVersion, "paint script");
  const Reader r{source};
  PaintScript script;
  if (const auto res = root.find("resolution"); res != root.end()) {
    if (!res->is_number_unsigned()) r.fail("field 'resolution'", "must be a power of two, got " + res->dump());
    script.resolution = res->get<uint32_t>();
  }
  if (const auto cells = root.find("hidden_cells"); cells != root.end()) {
    if (!cells->is_array()) r.fail("field 'hidden_cells'", "must be an array of [i, j, k] cells");
    for (const json& c : *cells) {
      if (!c.is_array() || c.size() != 3 || !c[0].is_number_integer() || !c[1].is_number_integer() || !c[2].is_number_integer())
        r.fail("field 'hidden_cells'", "a cell must be 3 integers, got " + c.dump());
      script.hiddenCells.push_back({c[0].get<int>(), c[1].get<int>(), c[2].get<int>()});
    }
  }
  const auto strokes = root.find("strokes");
  if (strokes == root.end() || !strokes->is_array()) r.fail("field 'strokes'", "missing or not an array");
  for (std::size_t s = 0; s < strokes->size(); ++s) {
    const json& stroke = (*strokes)[s];
    const std::string where = "stroke " + std::to_string(s);
    if (!stroke.is_object()) r.fail(where, "must be an object");
    ScriptStroke out{parseSurface(r, stroke, where), parseBrush(r, stroke, where), {}, 0.0f, {}};
    if (const auto w = stroke.find("weights_of"); w != stroke.end()) {
      if (!w->is_string()) r.fail(where, "field 'weights_of' must name a morph target");
      out.weightsOf = w->get<std::string>();
      out.weight = r.number(stroke, "weight", 0.0f, where);
      if (!(out.weight >= 0.0f && out.weight <= 1.0f)) r.fail(where, "field 'weight' must lie in [0, 1]");
    }
    const auto points = stroke.find("points");
    if (points == stroke.end() || !points->is_array() || points->empty())
      r.fail(where, "field 'points' must be a non-empty array");
    for (std::size_t k = 0; k < points->size(); ++k)
      out.points.push_back(parsePoint(r, (*points)[k], where + ", point " + std::to_string(k)));
    script.strokes.push_back(std::move(out));
  }
  return script;
}

PaintScript readPaintScript(const std::filesystem::path& path) {
  return parsePaintScript(readTextFile(path, "cannot open the paint script"), path.string());
}

ScriptResult runPaintScript(const PaintScript& script, Asset& asset, PaintCanvas& canvas, const std::string& source) {
  const std::vector<bool> hidden = hiddenFaces(asset, script.hiddenCells);
  // One evaluated surface per choice the script uses.
  std::map<std::tuple<uint32_t, float, uint32_t>, std::unique_ptr<PaintSurface>> surfaces;
  ScriptResult result;
  for (std::size_t s = 0; s < script.strokes.size(); ++s) {
    const ScriptStroke& stroke = script.strokes[s];
    const float w = stroke.surface.kind == SurfaceKind::Morph ? stroke.surface.morphWeight : 0.0f;
    // Weight strokes need every tile texel among the surface's texels (weight_painting.h).
    const uint32_t resolution =
        stroke.weightsOf.empty() ? canvas.resolution() : std::max(canvas.resolution(), kWeightSurfaceResolution);
    std::unique_ptr<PaintSurface>& surface = surfaces[{uint32_t(stroke.surface.kind), w, resolution}];
    if (!surface) surface = std::make_unique<PaintSurface>(asset, stroke.surface, resolution);
    uint32_t target = 0;
    if (!stroke.weightsOf.empty()) {
      const auto found = std::find_if(asset.morphTargets.begin(), asset.morphTargets.end(),
                                      [&](const AssetMorphTarget& t) { return t.name == stroke.weightsOf; });
      if (found == asset.morphTargets.end())
        throw InputError(source + ": stroke " + std::to_string(s) + ": the asset has no morph target '" +
                         stroke.weightsOf + "'; name one it was baked with");
      target = uint32_t(found - asset.morphTargets.begin());
    }
    glm::vec3 previous(0.0f);
    for (std::size_t k = 0; k < stroke.points.size(); ++k) {
      const ScriptPoint& p = stroke.points[k];
      const std::string where = source + ": stroke " + std::to_string(s) + ", point " + std::to_string(k);
      glm::vec3 centre = p.position;
      if (p.kind == ScriptPoint::Kind::FaceUv) {
        if (p.face >= asset.base.quads.size())
          throw InputError(where + ": face " + std::to_string(p.face) + " does not exist (the asset has " +
                           std::to_string(asset.base.quads.size()) + " base faces)");
        centre = surface->position(p.face, p.u, p.v);
      } else if (p.kind == ScriptPoint::Kind::Ray) {
        const std::optional<SurfaceHit> hit = surface->intersect(p.ray, hidden);
        if (!hit) throw InputError(where + ": the ray misses the surface (or hits only hidden cells); aim it at the model");
        result.rayHits.push_back(*hit);
        centre = hit->point;
      }
      if (stroke.weightsOf.empty()) {
        const StampResult r = k == 0 ? canvas.stamp(*surface, centre, stroke.brush, hidden)
                                     : canvas.drag(*surface, previous, centre, stroke.brush, hidden);
        result.texels += r.texels;
      } else {
        const float step = stroke.brush.spacing * stroke.brush.radius * surface->diagonal();
        const int stamps = k == 0 ? 1 : std::max(1, int(std::ceil(glm::length(centre - previous) / step)));
        for (int n = 1; n <= stamps; ++n) {
          const glm::vec3 chord = previous + (centre - previous) * (float(n) / float(stamps));
          // Along the same path a colour drag takes (PaintCanvas::drag).
          const glm::vec3 at = k == 0 || n == stamps ? centre : surface->nearestTexelPoint(chord, hidden);
          result.texels += stampMorphWeights(asset, target, *surface, at, stroke.brush, stroke.weight, hidden).texels;
        }
      }
      result.stamps += 1;
      previous = centre;
    }
  }
  return result;
}

}  // namespace cubist::paint
