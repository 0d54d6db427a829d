// Shared texels and tile mip chains (displacement_sampling.h, "Mip level m of a tile").
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "cubist/baker/displacement/displacement.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

// Tile coordinates of corner c (0..3) at resolution r.
std::pair<uint32_t, uint32_t> cornerTexel(int c, uint32_t r) {
  switch (c) {
    case 0: return {0, 0};
    case 1: return {r, 0};
    case 2: return {r, r};
    default: return {0, r};
  }
}

// Tile coordinates of canonical texel t (0..r) of edge k of a quad (bit k of edgeFlags:
// canonical direction against increasing u / v).
std::pair<uint32_t, uint32_t> edgeTexel(int k, bool reversed, uint32_t t, uint32_t r) {
  const uint32_t w = reversed ? r - t : t;
  switch (k) {
    case 0: return {w, 0};
    case 1: return {r, w};
    case 2: return {w, r};
    default: return {0, w};
  }
}

uint32_t flagsOf(const std::array<uint32_t, 4>& q) {
  return (q[0] > q[1] ? 1u : 0u) | (q[1] > q[2] ? 2u : 0u) | (q[3] > q[2] ? 4u : 0u) |
         (q[0] > q[3] ? 8u : 0u);
}

// Edge k of a quad runs between corners k and k+1.
std::pair<uint32_t, uint32_t> edgeKey(const std::array<uint32_t, 4>& q, int k) {
  const uint32_t a = q[std::size_t(k)], b = q[std::size_t((k + 1) % 4)];
  return {std::min(a, b), std::max(a, b)};
}

struct EdgeUse {
  uint32_t face;
  int edge;
};

struct Topology {
  std::vector<std::vector<std::pair<uint32_t, int>>> vertexCorners;  // (face, corner)
  std::vector<std::vector<EdgeUse>> edges;                           // canonical order by key
};

Topology topologyOf(const QuadMesh& base) {
  Topology t;
  t.vertexCorners.resize(base.positions.size());
  std::map<std::pair<uint32_t, uint32_t>, std::vector<EdgeUse>> edges;
  for (uint32_t f = 0; f < base.quads.size(); ++f) {
    for (int c = 0; c < 4; ++c) {
      t.vertexCorners[base.quads[f][std::size_t(c)]].push_back({f, c});
      edges[edgeKey(base.quads[f], c)].push_back({f, c});
    }
  }
  for (auto& [key, uses] : edges) {
    CUBIST_ASSERT(uses.size() == 2, "the base mesh is closed and edge-manifold");
    t.edges.push_back(std::move(uses));
  }
  return t;
}

void normaliseTexel(float* t) {
  const double len = std::sqrt(double(t[0]) * double(t[0]) + double(t[1]) * double(t[1]) + double(t[2]) * double(t[2]));
  if (len > 0.0)
    for (int c = 0; c < 3; ++c) t[c] = float(double(t[c]) / len);
}

// Writes `value` (channels floats) into every texel of the group.
void writeGroup(FaceTiles& tiles, const std::vector<SharedTexel>& group, const float* value) {
  for (const SharedTexel& s : group) std::copy(value, value + tiles.channels, tiles.at(s.face, s.i, s.j));
}

}  // namespace

std::vector<std::vector<SharedTexel>> sharedTexelGroups(const QuadMesh& base, uint32_t r) {
  const Topology topology = topologyOf(base);
  std::vector<std::vector<SharedTexel>> groups;
  for (const auto& corners : topology.vertexCorners) {
    if (corners.empty()) continue;
    std::vector<SharedTexel>& g = groups.emplace_back();
    for (const auto& [f, c] : corners) {
      const auto [i, j] = cornerTexel(c, r);
      g.push_back({f, i, j});
    }
  }
  for (const std::vector<EdgeUse>& uses : topology.edges) {
    for (uint32_t t = 1; t < r; ++t) {
      std::vector<SharedTexel>& g = groups.emplace_back();
      for (const EdgeUse& e : uses) {
        const bool reversed = ((flagsOf(base.quads[e.face]) >> e.edge) & 1u) != 0;
        const auto [i, j] = edgeTexel(e.edge, reversed, t, r);
        g.push_back({e.face, i, j});
      }
    }
  }
  return groups;
}

std::vector<FaceTiles> buildTileMips(const QuadMesh& base, const FaceTiles& level0, bool normalise) {
  CUBIST_ASSERT(level0.size >= 1 && (level0.size & (level0.size - 1)) == 0, "tile size is a power of two");
  const Topology topology = topologyOf(base);
  const std::size_t faces = base.quads.size();
  const uint32_t ch = level0.channels;
  // The vertices' values: level 0's corner texel (identical in every face already).
  std::vector<std::vector<float>> vertexValue(topology.vertexCorners.size());
  for (std::size_t v = 0; v < topology.vertexCorners.size(); ++v) {
    if (topology.vertexCorners[v].empty()) continue;
    const auto [f, c] = topology.vertexCorners[v].front();
    const auto [i, j] = cornerTexel(c, level0.size);
    const float* t = level0.at(f, i, j);
    vertexValue[v].assign(t, t + ch);
  }

  std::vector<FaceTiles> levels{level0};
  std::vector<float> edgeValues;
  const uint32_t tileLevels = displacement_sampling::cubistTileLevelCount(level0.size);
  while (levels.size() < tileLevels) {
    const FaceTiles& fine = levels.back();
    FaceTiles coarse;
    coarse.size = fine.size / 2;
    coarse.channels = ch;
    coarse.data.assign(faces * (coarse.size + 1) * (coarse.size + 1) * ch, 0.0f);
    const uint32_t r = coarse.size;
    // Interior: 3x3 tent around (2i, 2j).
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < faces; ++f) {
      for (uint32_t j = 1; j < r; ++j)
        for (uint32_t i = 1; i < r; ++i) {
          float* out = coarse.at(f, i, j);
          for (uint32_t c = 0; c < ch; ++c) {
            double s = 0.0;
            for (int dj = -1; dj <= 1; ++dj)
              for (int di = -1; di <= 1; ++di) {
                const double w = (di == 0 ? 2.0 : 1.0) * (dj == 0 ? 2.0 : 1.0);
                s += w * double(fine.at(f, uint32_t(int(2 * i) + di), uint32_t(int(2 * j) + dj))[c]);
              }
            out[c] = float(s / 16.0);
          }
          if (normalise) normaliseTexel(out);
        }
    }
    // Edges: 1D tent in canonical order from the first face's texels, written to both.
    for (const std::vector<EdgeUse>& uses : topology.edges) {
      const EdgeUse& a = uses.front();
      const bool reversedA = ((flagsOf(base.quads[a.face]) >> a.edge) & 1u) != 0;
      edgeValues.assign(std::size_t(r + 1) * ch, 0.0f);
      for (uint32_t t = 1; t < r; ++t) {
        for (uint32_t c = 0; c < ch; ++c) {
          double s = 0.0;
          for (int dt = -1; dt <= 1; ++dt) {
            const auto [i, j] = edgeTexel(a.edge, reversedA, uint32_t(int(2 * t) + dt), fine.size);
            s += (dt == 0 ? 2.0 : 1.0) * double(fine.at(a.face, i, j)[c]);
          }
          edgeValues[t * ch + c] = float(s / 4.0);
        }
        if (normalise) normaliseTexel(&edgeValues[t * ch]);
      }
      for (const EdgeUse& e : uses) {
        const bool reversed = ((flagsOf(base.quads[e.face]) >> e.edge) & 1u) != 0;
        for (uint32_t t = 1; t < r; ++t) {
          const auto [i, j] = edgeTexel(e.edge, reversed, t, r);
          std::copy_n(&edgeValues[t * ch], ch, coarse.at(e.face, i, j));
        }
      }
    }
    // Corners: the vertex's one value, at every level.
    for (std::size_t v = 0; v < topology.vertexCorners.size(); ++v) {
      for (const auto& [f, c] : topology.vertexCorners[v]) {
        const auto [i, j] = cornerTexel(c, r);
        std::copy(vertexValue[v].begin(), vertexValue[v].end(), coarse.at(f, i, j));
      }
    }
    levels.push_back(std::move(coarse));
  }
  return levels;
}

// Level 0: average every shared group and write it back to all its texels.
void shareTexels(const QuadMesh& base, FaceTiles& tiles, bool normalise) {
  std::vector<double> sum(tiles.channels);
  std::vector<float> value(tiles.channels);
  for (const std::vector<SharedTexel>& group : sharedTexelGroups(base, tiles.size)) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (const SharedTexel& s : group)
      for (uint32_t c = 0; c < tiles.channels; ++c) sum[c] += double(tiles.at(s.face, s.i, s.j)[c]);
    for (uint32_t c = 0; c < tiles.channels; ++c) value[c] = float(sum[c] / double(group.size()));
    if (normalise) normaliseTexel(value.data());
    writeGroup(tiles, group, value.data());
  }
}

}  // namespace cubist
