// report.json's worst places against an independent distance computation: the fixture's
// bunny-small bake (sample.cubist and sample.report.json), its dense surface rebuilt from the
// asset, and both one-sided distances to the input mesh measured here by brute force over a
// uniform grid of triangles (no Embree, none of the baker's code).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/mesh.h"
#include "run_process.h"

namespace {

namespace fs = std::filesystem;
using glm::dvec3;

struct Triangles {
  std::vector<dvec3> x;
  std::vector<std::array<uint32_t, 3>> t;
};

// A plain OFF reader for the content mesh (triangles only, as bunny-small is).
Triangles readOff(const fs::path& path) {
  std::ifstream in(path);
  std::string magic;
  std::size_t v = 0, f = 0, e = 0;
  in >> magic >> v >> f >> e;
  Triangles m;
  m.x.resize(v);
  for (dvec3& p : m.x) in >> p.x >> p.y >> p.z;
  for (std::size_t i = 0; i < f; ++i) {
    std::size_t n = 0;
    std::array<uint32_t, 3> tri{};
    in >> n >> tri[0] >> tri[1] >> tri[2];
    EXPECT_EQ(n, 3u);
    m.t.push_back(tri);
  }
  EXPECT_TRUE(in) << path;
  return m;
}

// The closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
dvec3 closestOnTriangle(const dvec3& p, const dvec3& a, const dvec3& b, const dvec3& c) {
  const dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Triangles bucketed by their boxes into cubic cells; a query visits shells of cells around
// its point until the shell is farther than the best distance so far.
class TriangleGrid {
public:
  TriangleGrid(const Triangles& m, double cell) : m_(m), cell_(cell) {
    for (uint32_t i = 0; i < m.t.size(); ++i) {
      dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
      for (const uint32_t v : m.t[i]) lo = glm::min(lo, m.x[v]), hi = glm::max(hi, m.x[v]);
      const glm::ivec3 a = cellOf(lo), b = cellOf(hi);
      for (int z = a.z; z <= b.z; ++z)
        for (int y = a.y; y <= b.y; ++y)
          for (int x = a.x; x <= b.x; ++x) cells_[key({x, y, z})].push_back(i);
      lo_ = glm::min(lo_, lo);
      hi_ = glm::max(hi_, hi);
    }
  }
  // The closest point of the triangles to p.
  dvec3 closest(const dvec3& p) const {
    const glm::ivec3 c = cellOf(p);
    double best = std::numeric_limits<double>::infinity();
    dvec3 at(0.0);
    const int reach = int(std::ceil(glm::length(hi_ - lo_) / cell_)) + 2;
    for (int r = 0; r <= reach; ++r) {
      if (r > 1 && (r - 1) * cell_ > best) break;  // every unvisited cell is farther than that
      for (int z = -r; z <= r; ++z)
        for (int y = -r; y <= r; ++y)
          for (int x = -r; x <= r; ++x) {
            if (std::max({std::abs(x), std::abs(y), std::abs(z)}) != r) continue;
            const auto found = cells_.find(key(c + glm::ivec3(x, y, z)));
            if (found == cells_.end()) continue;
            for (const uint32_t i : found->second) {
              const auto& t = m_.t[i];
              const dvec3 q = closestOnTriangle(p, m_.x[t[0]], m_.x[t[1]], m_.x[t[2]]);
              const double d = glm::distance(p, q);
              if (d < best) best = d, at = q;
            }
          }
    }
    return at;
  }

private:
  glm::ivec3 cellOf(const dvec3& p) const { return glm::ivec3(glm::floor(p / cell_)); }
  static int64_t key(const glm::ivec3& c) {
    return (int64_t(c.x + (1 << 20)) << 42) | (int64_t(c.y + (1 << 20)) << 21) | int64_t(c.z + (1 << 20));
  }
  const Triangles& m_;
  double cell_;
  std::unordered_map<int64_t, std::vector<uint32_t>> cells_;
  dvec3 lo_{std::numeric_limits<double>::max()}, hi_{-std::numeric_limits<double>::max()};
};

struct Sample {
  double distance;
  dvec3 onMesh;  // where on M it is
};

TEST(HeatReport, TheWorstDistanceIsWhereAnIndependentMeasureFindsIt) {
  const fs::path dir = fs::path(CUBIST_BINARY_DIR) / "test-output";
  ASSERT_TRUE(fs::exists(dir / "sample.report.json")) << "the CubistSampleAsset fixture makes it";
  std::ifstream in(dir / "sample.report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  const cubist::Asset asset = cubist::readAsset(dir / "sample.cubist");
  const Triangles mesh = readOff(fs::path(CUBIST_CONTENT_DIR) / "meshes/bunny-small.off");

  // The dense surface as the asset draws it at the baked tile size (as the bake measured it).
  const uint32_t r = nlohmann::json::parse(asset.metadataJson)["settings"]["baked_tile_size"].get<uint32_t>();
  cubist::QuadMesh base;
  for (const glm::vec3& p : asset.base.positions) base.positions.emplace_back(p);
  base.quads = asset.base.quads;
  const cubist::AccPatches patches = cubist::buildAccPatches(base);
  Triangles dense;
  for (uint32_t f = 0; f < asset.base.quads.size(); ++f) {
    const uint32_t first = uint32_t(dense.x.size());
    for (uint32_t j = 0; j <= r; ++j)
      for (uint32_t i = 0; i <= r; ++i)
        dense.x.emplace_back(cubist::displacedPosition(asset, patches, f, float(i) / float(r), float(j) / float(r), float(r)));
    for (uint32_t j = 0; j < r; ++j)
      for (uint32_t i = 0; i < r; ++i) {
        const uint32_t a = first + j * (r + 1) + i, b = a + 1, c = a + r + 2, d = a + r + 1;
        dense.t.push_back({a, b, c});
        dense.t.push_back({a, c, d});
      }
  }

  dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const dvec3& p : mesh.x) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double diagonal = glm::distance(lo, hi);
  // M's vertices and centroids to the dense surface; the dense points and quad centres to M.
  std::vector<Sample> samples;
  const TriangleGrid toDense(dense, 0.01 * diagonal), toMesh(mesh, 0.02 * diagonal);
  std::vector<dvec3> meshPoints = mesh.x;
  for (const auto& t : mesh.t) meshPoints.push_back((mesh.x[t[0]] + mesh.x[t[1]] + mesh.x[t[2]]) / 3.0);
  for (const dvec3& p : meshPoints) samples.push_back({glm::distance(p, toDense.closest(p)) / diagonal, p});
  std::vector<dvec3> densePoints = dense.x;
  for (std::size_t q = 0; q + 1 < dense.t.size(); q += 2)
    densePoints.push_back(0.5 * (dense.x[dense.t[q][0]] + dense.x[dense.t[q][1] + r + 1]));
  for (const dvec3& p : densePoints) {
    const dvec3 q = toMesh.closest(p);
    samples.push_back({glm::distance(p, q) / diagonal, q});
  }
  const auto largest = std::max_element(samples.begin(), samples.end(),
                                        [](const Sample& a, const Sample& b) { return a.distance < b.distance; });

  const nlohmann::json& places = report["heat_maps"]["distance"]["worst_places"];
  ASSERT_FALSE(places.empty());
  const auto positionOf = [](const nlohmann::json& place) {
    return dvec3(place["position"][0].get<double>(), place["position"][1].get<double>(), place["position"][2].get<double>());
  };
  const double worst = places[0]["value"].get<double>();
  const dvec3 at = positionOf(places[0]);
  std::printf("reported worst %.6f at (%.4f, %.4f, %.4f); measured here %.6f at (%.4f, %.4f, %.4f)\n", worst, at.x, at.y,
              at.z, largest->distance, largest->onMesh.x, largest->onMesh.y, largest->onMesh.z);
  // It is the surface's distance: the report's own figure, and no place is farther.
  EXPECT_DOUBLE_EQ(worst, report["displacement"]["hausdorff"].get<double>());
  EXPECT_NEAR(worst, largest->distance, 0.02 * worst);
  // Near the reported place the distance really is that large (the samples within a hundredth
  // of the diagonal of it, measured here).
  double near = 0.0;
  for (const Sample& s : samples)
    if (glm::distance(s.onMesh, at) < 0.01 * diagonal) near = std::max(near, s.distance);
  EXPECT_NEAR(near, worst, 0.02 * worst);
  // And where this measure finds the largest distance, the list has a place (worst first, each
  // at least placeSeparation, 5% of the diagonal, from the ones before it).
  double nearestPlace = std::numeric_limits<double>::infinity();
  for (const nlohmann::json& place : places)
    nearestPlace = std::min(nearestPlace, glm::distance(positionOf(place), largest->onMesh));
  EXPECT_LT(nearestPlace, 0.05 * diagonal);
  for (std::size_t k = 1; k < places.size(); ++k) {
    EXPECT_LE(places[k]["value"].get<double>(), places[k - 1]["value"].get<double>());
    for (std::size_t l = 0; l < k; ++l) EXPECT_GE(glm::distance(positionOf(places[k]), positionOf(places[l])), 0.05 * diagonal);
  }
}

// --no-heat-maps leaves the chunk out and nothing else: the report's heat maps are the same,
// and the other chunks' bytes too (the asset with them is the one without plus HEAT).
TEST(HeatReport, NoHeatMapsLeavesOnlyTheChunkOut) {
  const fs::path dir = fs::path(CUBIST_TEST_OUTPUT_DIR) / "heat-report";
  fs::create_directories(dir);
  const fs::path content(CUBIST_CONTENT_DIR);
  nlohmann::json reports[2];
  std::optional<cubist::Asset> assets[2];
  for (int with = 0; with < 2; ++with) {
    const std::string name = with ? "with" : "without";
    std::vector<std::string> args = {CUBIST_BAKE_EXE, "--mesh", (content / "meshes/bunny-small.off").string(),
                                     "--polycube", (content / "bunny-small.polycube.json").string(), "--strokes",
                                     (content / "bunny-small.strokes.json").string(), "--levels", "2", "-o",
                                     (dir / (name + ".cubist")).string(), "--report", (dir / (name + ".json")).string()};
    if (!with) args.push_back("--no-heat-maps");
    const cubist::test::ProcessResult run = cubist::test::runProcess(args);
    ASSERT_EQ(run.exitCode, 0) << run.output;
    std::ifstream in(dir / (name + ".json"));
    reports[with] = nlohmann::json::parse(in);
    assets[with] = cubist::readAsset(dir / (name + ".cubist"));
  }
  EXPECT_FALSE(assets[0]->heatMaps.has_value());
  ASSERT_TRUE(assets[1]->heatMaps.has_value());
  EXPECT_EQ(reports[0]["heat_maps"], reports[1]["heat_maps"]);
  EXPECT_EQ(reports[0]["heat_maps"]["distance"]["worst_places"].size(), 5u);
  EXPECT_EQ(assets[0]->displacement->displacement.words, assets[1]->displacement->displacement.words);
  assets[0]->heatMaps = assets[1]->heatMaps;
  EXPECT_TRUE(cubist::encodeAsset(*assets[0]) == cubist::encodeAsset(*assets[1]));
}

}  // namespace
