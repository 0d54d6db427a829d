// strokes.json parsing, and pairing the traced strokes of M and P through their crossings.
#include "cubist/baker/strokes/strokes.h"

#include <omp.h>

#include <algorithm>
#include <exception>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "cubist/engine/error.h"
#include "cubist/engine/versioned_json.h"

namespace cubist {
namespace {

using Json = nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& what) { throw InputError(source + ": " + what); }

std::string strokeLabel(std::size_t index, const std::string& name) {
  std::string label = std::string("stroke ") + std::to_string(index);
  if (!name.empty()) label += std::string(" ('") + name + "')";
  return label;
}

glm::dvec3 parsePoint(const Json& value, const std::string& what, const std::string& source) {
  if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() || !value[2].is_number())
    fail(source, what + " must be an [x, y, z] array of numbers, got " + value.dump());
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

std::vector<glm::dvec3> parsePoints(const Json& stroke, const char* field, const std::string& label,
                                    const std::string& source) {
  const auto it = stroke.find(field);
  if (it == stroke.end() || it->is_null()) return {};
  if (!it->is_array()) fail(source, label + " field '" + field + "' must be an array of [x, y, z] points, got " + it->dump());
  std::vector<glm::dvec3> points;
  for (std::size_t i = 0; i < it->size(); ++i)
    points.push_back(parsePoint((*it)[i], label + " field '" + field + "[" + std::to_string(i) + "]'", source));
  return points;
}

StrokeSpec parseStroke(const Json& s, std::size_t index, const std::string& source) {
  StrokeSpec stroke;
  if (!s.is_object()) fail(source, strokeLabel(index, "") + " must be a JSON object, got " + s.dump());
  if (const auto it = s.find("name"); it != s.end()) {
    if (!it->is_string()) fail(source, strokeLabel(index, "") + " field 'name' must be a string, got " + it->dump());
    stroke.name = it->get<std::string>();
  }
  const std::string label = strokeLabel(index, stroke.name);
  if (const auto it = s.find("closed"); it != s.end()) {
    if (!it->is_boolean()) fail(source, label + " field 'closed' must be true or false, got " + it->dump());
    stroke.closed = it->get<bool>();
  }
  stroke.meshPoints = parsePoints(s, "mesh", label, source);
  stroke.polycubePoints = parsePoints(s, "polycube", label, source);
  const std::size_t m = stroke.meshPoints.size(), p = stroke.polycubePoints.size();
  if (m == 0 && p == 0) fail(source, label + " has no points; give it 'mesh' and 'polycube' points or remove it");
  if (m == 0 || p == 0)
    fail(source, label + " has " + std::to_string(m ? m : p) + " points on the " + (m ? "mesh" : "polycube") +
                     " but none on the " + (m ? "polycube" : "mesh") + "; every stroke needs both");
  const std::size_t needed = stroke.closed ? 3 : 2;
  for (auto [count, side] : {std::pair{m, "mesh"}, std::pair{p, "polycube"}})
    if (count < needed)
      fail(source, label + " has " + std::to_string(count) + " point(s) on the " + side + "; " +
                       (stroke.closed ? "a closed stroke needs at least 3" : "an open stroke needs at least 2"));
  return stroke;
}

}  // namespace

StrokeFile parseStrokes(std::string_view text, const std::string& source) {
  const Json root = parseVersionedJson(text, source, "cubist-strokes", kStrokesFormatVersion, "strokes");
  StrokeFile file;
  if (const auto cps = root.find("control_points"); cps != root.end() && !cps->is_null()) {
    if (!cps->is_array()) fail(source, "field 'control_points' must be an array, got " + cps->dump());
    if (!cps->empty() && cps->size() != 2)
      fail(source, "field 'control_points' has " + std::to_string(cps->size()) + " entries; give exactly two, or none");
    for (std::size_t i = 0; i < cps->size(); ++i) {
      const Json& cp = (*cps)[i];
      const std::string what = "field 'control_points[" + std::to_string(i) + "]";
      if (!cp.is_object() || !cp.contains("mesh") || !cp.contains("polycube"))
        fail(source, what + "' must be an object with 'mesh' and 'polycube' points, got " + cp.dump());
      file.controlPoints.push_back({parsePoint(cp["mesh"], what + ".mesh'", source),
                                    parsePoint(cp["polycube"], what + ".polycube'", source)});
    }
  }
  for (const char* setting : {"lattice_pairing", "lattice_samples", "relax", "relax_conformal", "relax_injective", "stretch"})
    if (root.contains(setting)) file.ignoredSettings.push_back(setting);
  if (const auto strokes = root.find("strokes"); strokes != root.end() && !strokes->is_null()) {
    if (!strokes->is_array()) fail(source, "field 'strokes' must be an array, got " + strokes->dump());
    for (std::size_t i = 0; i < strokes->size(); ++i) file.strokes.push_back(parseStroke((*strokes)[i], i, source));
  }
  return file;
}

StrokeFile readStrokes(const std::filesystem::path& path) {
  return parseStrokes(readTextFile(path, "cannot open the strokes file; check the path"), path.string());
}

// ---- crossings ------------------------------------------------------------------------------

namespace {

struct Occurrence {
  std::size_t stroke = 0, pos = 0;
};
struct Contact {
  uint32_t vertex = 0;
  std::vector<Occurrence> at;  // two or more
};
struct AlongEntry {
  std::size_t pos = 0, contact = 0;
  std::vector<std::size_t> others;  // the other strokes there (this one again for a self-crossing)
  bool endpoint = false;            // an open stroke's first or last vertex
  bool operator==(const AlongEntry& o) const { return others == o.others && endpoint == o.endpoint; }
};
struct SideContacts {
  std::vector<Contact> contacts;
  std::vector<std::vector<AlongEntry>> along;  // per stroke, by position
  std::map<std::pair<std::size_t, std::size_t>, int> pairCounts;
};

struct Side {
  const char* name;
  const TracedStrokes& traced;
};

uint64_t edgeKey(uint32_t a, uint32_t b) { return (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b); }

std::string pointText(const glm::dvec3& p) {
  std::ostringstream out;
  out.precision(4);
  out << '(' << p.x << ", " << p.y << ", " << p.z << ')';
  return out.str();
}

SideContacts findContacts(const Side& side, const std::vector<bool>& closed, const std::vector<std::string>& labels,
                          const std::string& source) {
  const auto& paths = side.traced.paths;
  // Strokes may cross at vertices but must not share edges: a shared stretch has no single
  // crossing point to split at.
  std::unordered_map<uint64_t, std::size_t> edgeStroke;
  for (std::size_t s = 0; s < paths.size(); ++s) {
    const std::size_t n = paths[s].size(), edges = closed[s] ? n : n - 1;
    for (std::size_t k = 0; k < edges; ++k) {
      const uint32_t a = paths[s][k], b = paths[s][(k + 1) % n];
      const auto [it, fresh] = edgeStroke.emplace(edgeKey(a, b), s);
      if (fresh) continue;
      const std::string where = std::string(" on the ") + side.name + " near " +
                                pointText(side.traced.mesh.positions[a]);
      if (it->second == s) fail(source, labels[s] + " runs over itself" + where + "; move its points so that it does not double back");
      fail(source, labels[it->second] + " and " + labels[s] + " run along the same stretch" + where +
                       "; strokes may cross but not overlap, so move them apart");
    }
  }
  std::map<uint32_t, std::vector<Occurrence>> at;  // ordered, so contact ids are deterministic
  for (std::size_t s = 0; s < paths.size(); ++s)
    for (std::size_t k = 0; k < paths[s].size(); ++k) at[paths[s][k]].push_back({s, k});
  SideContacts out;
  out.along.resize(paths.size());
  for (auto& [vertex, occurrences] : at) {
    if (occurrences.size() < 2) continue;
    const std::size_t id = out.contacts.size();
    for (std::size_t a = 0; a < occurrences.size(); ++a) {
      AlongEntry entry{occurrences[a].pos, id, {}, false};
      const std::size_t s = occurrences[a].stroke;
      entry.endpoint = !closed[s] && (entry.pos == 0 || entry.pos + 1 == paths[s].size());
      for (std::size_t b = 0; b < occurrences.size(); ++b) {
        if (b == a) continue;
        entry.others.push_back(occurrences[b].stroke);
        if (b > a) ++out.pairCounts[std::minmax(s, occurrences[b].stroke)];
      }
      std::sort(entry.others.begin(), entry.others.end());
      out.along[s].push_back(std::move(entry));
    }
    out.contacts.push_back({vertex, std::move(occurrences)});
  }
  for (auto& entries : out.along)
    std::sort(entries.begin(), entries.end(), [](const AlongEntry& x, const AlongEntry& y) { return x.pos < y.pos; });
  return out;
}

void checkPairCounts(const SideContacts& m, const SideContacts& p, const std::vector<std::string>& labels,
                     const std::string& source) {
  std::map<std::pair<std::size_t, std::size_t>, std::pair<int, int>> counts;
  for (const auto& [pair, n] : m.pairCounts) counts[pair].first = n;
  for (const auto& [pair, n] : p.pairCounts) counts[pair].second = n;
  for (const auto& [pair, n] : counts) {
    if (n.first == n.second) continue;
    const std::string who = pair.first == pair.second ? labels[pair.first] + " crosses itself"
                                                      : labels[pair.first] + " and " + labels[pair.second] + " meet";
    fail(source, who + " " + std::to_string(n.first) + " time(s) on the mesh but " + std::to_string(n.second) +
                     " on the polycube; every crossing must be on both surfaces, so move their points until they cross alike");
  }
}

std::string describe(const std::vector<AlongEntry>& entries, const std::vector<std::string>& labels) {
  std::string text;
  for (const AlongEntry& e : entries) {
    if (!text.empty()) text += ", ";
    for (std::size_t k = 0; k < e.others.size(); ++k) text += (k ? "+" : "") + labels[e.others[k]];
    if (e.endpoint) text += " (at its end)";
  }
  return text.empty() ? "nothing" : text;
}

// Rotation r such that P's k-th contact along stroke s corresponds to M's (k + r)-th; open strokes
// allow only r = 0. Also extends the contact correspondence M -> P.
std::size_t matchStroke(std::size_t s, bool closed, const SideContacts& m, const SideContacts& p,
                        std::vector<long>& mToP, std::vector<long>& pToM, const std::vector<std::string>& labels,
                        const std::string& source) {
  const auto& am = m.along[s];
  const auto& ap = p.along[s];
  const std::size_t n = am.size();
  if (ap.size() != n)
    fail(source, labels[s] + " meets the other strokes differently on the mesh (" + describe(am, labels) +
                     ") than on the polycube (" + describe(ap, labels) + "); make them alike on both surfaces");
  auto consistent = [&](std::size_t r) {
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t cm = am[k].contact, cp = ap[(k + r) % n].contact;
      if (mToP[cm] != -1 ? mToP[cm] != static_cast<long>(cp) : pToM[cp] != -1) return false;
    }
    return true;
  };
  std::optional<std::size_t> alike, rotation;  // signatures alike / also consistent so far
  const std::size_t tries = closed && n > 0 ? n : 1;
  for (std::size_t r = 0; r < tries && !rotation; ++r) {
    bool same = true;
    for (std::size_t k = 0; k < n && same; ++k) same = am[k] == ap[(k + r) % n];
    if (!same) continue;
    if (!alike) alike = r;
    if (consistent(r)) rotation = r;
  }
  if (!alike)
    fail(source, labels[s] + " meets the other strokes differently on the mesh (" + describe(am, labels) +
                     ") than on the polycube (" + describe(ap, labels) +
                     "); the strokes must cross and end on one another alike on both surfaces");
  if (!rotation)
    fail(source, labels[s] + " and " + describe(am, labels) +
                     " cross in a different order on the mesh than on the polycube; move the points so that the crossings come in the same order along every stroke");
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t cm = am[k].contact, cp = ap[(k + *rotation) % n].contact;
    mToP[cm] = static_cast<long>(cp);
    pToM[cp] = static_cast<long>(cm);
  }
  return *rotation;
}

// Pieces of one stroke path cut at the given positions (in order along the stroke, cyclic for
// a closed one). A closed stroke with one cut stays closed, rotated to start there.
std::vector<std::pair<std::vector<uint32_t>, bool>> cutPath(const std::vector<uint32_t>& path, bool closed,
                                                            const std::vector<std::size_t>& cuts) {
  std::vector<std::pair<std::vector<uint32_t>, bool>> pieces;
  const std::size_t n = path.size();
  if (!closed) {
    std::vector<std::size_t> bounds{0};
    bounds.insert(bounds.end(), cuts.begin(), cuts.end());
    bounds.push_back(n - 1);
    for (std::size_t k = 0; k + 1 < bounds.size(); ++k)
      pieces.push_back({std::vector<uint32_t>(path.begin() + static_cast<long>(bounds[k]),
                                              path.begin() + static_cast<long>(bounds[k + 1]) + 1),
                        false});
    return pieces;
  }
  if (cuts.size() <= 1) {
    std::vector<uint32_t> loop = path;
    if (!cuts.empty()) std::rotate(loop.begin(), loop.begin() + static_cast<long>(cuts[0]), loop.end());
    pieces.push_back({std::move(loop), true});
    return pieces;
  }
  for (std::size_t k = 0; k < cuts.size(); ++k) {
    std::vector<uint32_t> piece;
    const std::size_t end = cuts[(k + 1) % cuts.size()];
    for (std::size_t i = cuts[k];; i = (i + 1) % n) {
      piece.push_back(path[i]);
      if (i == end && piece.size() > 1) break;
    }
    pieces.push_back({std::move(piece), false});
  }
  return pieces;
}

std::vector<std::size_t> cutPositions(const std::vector<AlongEntry>& entries, std::size_t rotation) {
  std::vector<std::size_t> cuts;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const AlongEntry& e = entries[(k + rotation) % entries.size()];
    if (!e.endpoint) cuts.push_back(e.pos);
  }
  return cuts;
}

void addPieces(std::vector<SurfaceStroke>& out, const TracedStrokes& traced, std::size_t s, const StrokeSpec& spec,
               const std::vector<std::size_t>& cuts) {
  const auto pieces = cutPath(traced.paths[s], spec.closed, cuts);
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    SurfaceStroke stroke;
    stroke.name = spec.name.empty() ? std::string("stroke ") + std::to_string(s) : spec.name;
    if (pieces.size() > 1) stroke.name += std::string("/") + std::to_string(k + 1);
    stroke.closed = pieces[k].second;
    stroke.sourceStroke = s;
    stroke.generated = spec.generated;
    stroke.vertices = pieces[k].first;
    for (uint32_t v : stroke.vertices) stroke.points.push_back(traced.mesh.positions[v]);
    out.push_back(std::move(stroke));
  }
}

}  // namespace

SnappedStrokes snapStrokes(const StrokeFile& file, const TriangleMesh& mesh, const TriangleMesh& polycube,
                           const StrokeOptions& options, const std::string& source) {
  if (!(options.snapToleranceFraction > 0.0))
    throw InputError("--snap-tolerance must be greater than 0, got " + std::to_string(options.snapToleranceFraction));
  if (options.polycubeRefinement < 1 || options.polycubeRefinement > 64)
    throw InputError("the polycube refinement must be between 1 and 64, got " +
                     std::to_string(options.polycubeRefinement));
  StrokeSideInput meshIn{"mesh", {}, {}, {}, {}, options.snapToleranceFraction * boundingBox(mesh.positions).diagonal()};
  StrokeSideInput cubeIn{"polycube", {}, {}, {}, {},
                         options.snapToleranceFraction * boundingBox(polycube.positions).diagonal()};
  for (std::size_t s = 0; s < file.strokes.size(); ++s) {
    const StrokeSpec& spec = file.strokes[s];
    for (StrokeSideInput* in : {&meshIn, &cubeIn}) {
      in->strokes.push_back(in == &meshIn ? spec.meshPoints : spec.polycubePoints);
      in->closed.push_back(spec.closed);
      in->labels.push_back(strokeLabel(s, spec.name));
    }
  }
  for (const StrokeControlPoint& cp : file.controlPoints) {
    meshIn.controlPoints.push_back(cp.mesh);
    cubeIn.controlPoints.push_back(cp.polycube);
  }
  // The two sides are traced independently, so at once; a bad stroke is reported as it would
  // be one side after the other (the mesh's error first). Never more threads than the bake may
  // use (--threads 1: one after the other).
  TracedStrokes onMesh, onCube;
  std::exception_ptr meshError, cubeError;
  const int sectionThreads = std::min(2, omp_get_max_threads());
#pragma omp parallel sections num_threads(sectionThreads)
  {
#pragma omp section
    try {
      onMesh = traceStrokes(mesh, meshIn, source);
    } catch (...) {
      meshError = std::current_exception();
    }
#pragma omp section
    try {
      onCube = traceStrokes(refineTriangles(polycube, options.polycubeRefinement), cubeIn, source);
    } catch (...) {
      cubeError = std::current_exception();
    }
  }
  if (meshError) std::rethrow_exception(meshError);
  if (cubeError) std::rethrow_exception(cubeError);

  const auto& labels = meshIn.labels;
  const SideContacts m = findContacts({"mesh", onMesh}, meshIn.closed, labels, source);
  const SideContacts p = findContacts({"polycube", onCube}, cubeIn.closed, labels, source);
  checkPairCounts(m, p, labels, source);
  std::vector<long> mToP(m.contacts.size(), -1), pToM(p.contacts.size(), -1);
  SnappedStrokes out;
  for (std::size_t s = 0; s < file.strokes.size(); ++s) {
    const std::size_t r = matchStroke(s, file.strokes[s].closed, m, p, mToP, pToM, labels, source);
    addPieces(out.meshStrokes, onMesh, s, file.strokes[s], cutPositions(m.along[s], 0));
    addPieces(out.polycubeStrokes, onCube, s, file.strokes[s], cutPositions(p.along[s], r));
    CUBIST_ASSERT(out.meshStrokes.size() == out.polycubeStrokes.size(), "stroke pieces do not pair");
  }
  CUBIST_ASSERT(m.contacts.size() == p.contacts.size(), "crossings do not pair although their counts match");
  for (std::size_t c = 0; c < m.contacts.size(); ++c) {
    CUBIST_ASSERT(mToP[c] >= 0, "a crossing was not matched");
    const Contact& cm = m.contacts[c];
    const Contact& cp = p.contacts[static_cast<std::size_t>(mToP[c])];
    StrokeCrossing crossing;
    for (const Occurrence& o : cm.at) crossing.strokes.push_back(o.stroke);
    std::sort(crossing.strokes.begin(), crossing.strokes.end());
    crossing.meshVertex = cm.vertex;
    crossing.polycubeVertex = cp.vertex;
    crossing.meshPoint = onMesh.mesh.positions[cm.vertex];
    crossing.polycubePoint = onCube.mesh.positions[cp.vertex];
    out.crossings.push_back(std::move(crossing));
  }
  out.crossingCount = out.crossings.size();
  for (std::size_t c = 0; c < onMesh.controlPoints.size(); ++c)
    out.controlPoints.emplace_back(onMesh.controlPoints[c], onCube.controlPoints[c]);
  out.mesh = onMesh.mesh;
  out.polycube = onCube.mesh;
  return out;
}

namespace {

Json pointsJson(const std::vector<glm::dvec3>& points) {
  Json list = Json::array();
  for (const glm::dvec3& p : points) list.push_back({p.x, p.y, p.z});
  return list;
}

}  // namespace

std::string strokesJson(const StrokeFile& file) {
  Json root;
  root["format"] = "cubist-strokes";
  root["version"] = kStrokesFormatVersion;
  root["control_points"] = Json::array();
  for (const StrokeControlPoint& c : file.controlPoints)
    root["control_points"].push_back({{"mesh", pointsJson({c.mesh})[0]}, {"polycube", pointsJson({c.polycube})[0]}});
  root["strokes"] = Json::array();
  for (const StrokeSpec& stroke : file.strokes) {
    if (stroke.generated) continue;
    root["strokes"].push_back({{"name", stroke.name}, {"closed", stroke.closed},
                               {"mesh", pointsJson(stroke.meshPoints)}, {"polycube", pointsJson(stroke.polycubePoints)}});
  }
  return root.dump(1) + "\n";
}

}  // namespace cubist
