// Shared texels and tile mip chains (displacement_sampling.h, "Mip level m of a tile").
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "cubist/baker/displacement/displacement.h"
#include "cubist/engine/acc_patches.h"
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

// Writes `value` (channels floats) into every texel of the group.
void writeGroup(FaceTiles& tiles, const std::vector<SharedTexel>& group, const float* value) {
  for (const SharedTexel& s : group) std::copy(value, value + tiles.channels, tiles.at(s.face, s.i, s.j));
}

}  // namespace

std::pair<uint32_t, uint32_t> canonicalEdgeTexel(int k, bool reversed, uint32_t t, uint32_t r) {
  const uint32_t w = reversed ? r - t : t;
  switch (k) {
    case 0: return {w, 0};
    case 1: return {r, w};
    case 2: return {w, r};
    default: return {0, w};
  }
}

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
        const bool reversed = ((quadEdgeFlags(base.quads[e.face]) >> e.edge) & 1u) != 0;
        const auto [i, j] = canonicalEdgeTexel(e.edge, reversed, t, r);
        g.push_back({e.face, i, j});
      }
    }
  }
  return groups;
}

std::vector<std::array<uint32_t, 4>> edgeSizes(const QuadMesh& base, const std::vector<uint32_t>& sizes) {
  CUBIST_ASSERT(sizes.size() == base.quads.size(), "one size per face");
  const Topology topology = topologyOf(base);
  std::vector<std::array<uint32_t, 4>> result(base.quads.size(), {0, 0, 0, 0});
  for (const std::vector<EdgeUse>& uses : topology.edges) {
    const uint32_t e = std::min(sizes[uses[0].face], sizes[uses[1].face]);
    for (const EdgeUse& use : uses) result[use.face][std::size_t(use.edge)] = e;
  }
  return result;
}

namespace {

// (r+1) canonical values of an edge at resolution r at `t`, `channels` each.
struct EdgeChain {
  uint32_t size = 0;
  std::vector<std::vector<float>> levels;  // level n: resolution size >> n
};

// Writes the edge's values for a face level of resolution r into that face's edge row: the
// edge's own level where the edge has resolution r, else its finest level interpolated.
void writeEdgeRow(TileChains& chains, const EdgeChain& edge, const EdgeUse& use, bool reversed, uint32_t level) {
  namespace ds = displacement_sampling;
  const uint32_t ch = chains.channels;
  const uint32_t r = chains.faces[use.face].size >> level;
  if (r <= edge.size) {
    const std::vector<float>& values = edge.levels[ds::cubistLog2(edge.size) - ds::cubistLog2(r)];
    for (uint32_t t = 0; t <= r; ++t) {
      const auto [i, j] = canonicalEdgeTexel(use.edge, reversed, t, r);
      std::copy_n(&values[std::size_t(t) * ch], ch, chains.at(use.face, level, i, j));
    }
    return;
  }
  const std::vector<float>& values = edge.levels.front();
  const uint32_t ratio = r / edge.size;
  for (uint32_t t = 0; t <= r; ++t) {
    const uint32_t k = std::min(t / ratio, edge.size - 1);
    const double f = double(t - k * ratio) / double(ratio);
    const auto [i, j] = canonicalEdgeTexel(use.edge, reversed, t, r);
    float* out = chains.at(use.face, level, i, j);
    for (uint32_t c = 0; c < ch; ++c)
      out[c] = f == 0.0 ? values[std::size_t(k) * ch + c]
                        : float((1.0 - f) * double(values[std::size_t(k) * ch + c]) +
                                f * double(values[std::size_t(k + 1) * ch + c]));
  }
}

EdgeChain edgeChainOf(const QuadMesh& base, const FaceTiles& fine, const std::vector<EdgeUse>& uses, uint32_t e) {
  const EdgeUse& a = uses.front();
  const bool reversedA = ((quadEdgeFlags(base.quads[a.face]) >> a.edge) & 1u) != 0;
  const uint32_t ch = fine.channels;
  const uint32_t stride = fine.size / e;
  EdgeChain edge;
  edge.size = e;
  std::vector<float>& level0 = edge.levels.emplace_back(std::size_t(e + 1) * ch);
  for (uint32_t t = 0; t <= e; ++t) {
    const auto [i, j] = canonicalEdgeTexel(a.edge, reversedA, t * stride, fine.size);
    std::copy_n(fine.at(a.face, i, j), ch, &level0[std::size_t(t) * ch]);
  }
  const uint32_t levels = displacement_sampling::cubistTileLevelCount(e);
  for (uint32_t n = 1; n < levels; ++n) {
    const std::vector<float>& above = edge.levels.back();
    const uint32_t r = e >> n;
    std::vector<float> values(std::size_t(r + 1) * ch);
    std::copy_n(above.begin(), ch, values.begin());
    std::copy_n(above.end() - ch, ch, values.end() - ch);
    for (uint32_t t = 1; t < r; ++t)
      for (uint32_t c = 0; c < ch; ++c)
        values[std::size_t(t) * ch + c] =
            float((double(above[std::size_t(2 * t - 1) * ch + c]) + 2.0 * double(above[std::size_t(2 * t) * ch + c]) +
                   double(above[std::size_t(2 * t + 1) * ch + c])) /
                  4.0);
    edge.levels.push_back(std::move(values));
  }
  return edge;
}

}  // namespace

TileChains buildTileChains(const QuadMesh& base, const FaceTiles& fine, const std::vector<uint32_t>& sizes) {
  namespace ds = displacement_sampling;
  CUBIST_ASSERT(fine.size >= 1 && (fine.size & (fine.size - 1)) == 0, "tile size is a power of two");
  CUBIST_ASSERT(sizes.size() == base.quads.size(), "one size per face");
  const Topology topology = topologyOf(base);
  const std::size_t faces = base.quads.size();
  const uint32_t ch = fine.channels;
  TileChains chains;
  chains.channels = ch;
  chains.faces.resize(faces);
  // Level 0 inside: the nested texels of the fine tile.
  for (std::size_t f = 0; f < faces; ++f) {
    const uint32_t R = sizes[f];
    CUBIST_ASSERT(R >= 1 && R <= fine.size && (R & (R - 1)) == 0 && fine.size % R == 0, "sizes nest in the fine tile");
    TileChain& chain = chains.faces[f];
    chain.size = R;
    chain.levels.resize(ds::cubistTileLevelCount(R));
    for (uint32_t m = 0; m < chain.levels.size(); ++m)
      chain.levels[m].assign(std::size_t((R >> m) + 1) * ((R >> m) + 1) * ch, 0.0f);
    const uint32_t stride = fine.size / R;
    for (uint32_t j = 0; j <= R; ++j)
      for (uint32_t i = 0; i <= R; ++i) std::copy_n(fine.at(f, i * stride, j * stride), ch, chains.at(f, 0, i, j));
  }
  // Edges: each one's chain, once, at the smaller face's resolution.
  std::vector<EdgeChain> edgeChains;
  edgeChains.reserve(topology.edges.size());
  for (const std::vector<EdgeUse>& uses : topology.edges)
    edgeChains.push_back(
        edgeChainOf(base, fine, uses, std::min(sizes[uses[0].face], sizes[uses[1].face])));
  const auto writeEdges = [&](uint32_t level) {
    for (std::size_t e = 0; e < topology.edges.size(); ++e)
      for (const EdgeUse& use : topology.edges[e]) {
        if (level >= chains.faces[use.face].levels.size()) continue;
        const bool reversed = ((quadEdgeFlags(base.quads[use.face]) >> use.edge) & 1u) != 0;
        writeEdgeRow(chains, edgeChains[e], use, reversed, level);
      }
  };
  writeEdges(0);
  // The vertices' values: the fine corner texel (identical in every face already).
  std::vector<std::vector<float>> vertexValue(topology.vertexCorners.size());
  for (std::size_t v = 0; v < topology.vertexCorners.size(); ++v) {
    if (topology.vertexCorners[v].empty()) continue;
    const auto [f, c] = topology.vertexCorners[v].front();
    const auto [i, j] = cornerTexel(c, fine.size);
    vertexValue[v].assign(fine.at(f, i, j), fine.at(f, i, j) + ch);
  }
  uint32_t deepest = 0;
  for (const TileChain& chain : chains.faces) deepest = std::max(deepest, uint32_t(chain.levels.size()));
  for (uint32_t m = 1; m < deepest; ++m) {
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < faces; ++f) {
      if (m >= chains.faces[f].levels.size()) continue;
      const uint32_t r = chains.faces[f].size >> m;
      for (uint32_t j = 1; j < r; ++j)
        for (uint32_t i = 1; i < r; ++i) {
          float* out = chains.at(f, m, i, j);
          for (uint32_t c = 0; c < ch; ++c) {
            double s = 0.0;
            for (int dj = -1; dj <= 1; ++dj)
              for (int di = -1; di <= 1; ++di) {
                const double w = (di == 0 ? 2.0 : 1.0) * (dj == 0 ? 2.0 : 1.0);
                s += w * double(chains.at(f, m - 1, uint32_t(int(2 * i) + di), uint32_t(int(2 * j) + dj))[c]);
              }
            out[c] = float(s / 16.0);
          }
        }
    }
    writeEdges(m);
  }
  // Corners: the vertex's one value, at every level.
  for (std::size_t v = 0; v < topology.vertexCorners.size(); ++v)
    for (const auto& [f, c] : topology.vertexCorners[v])
      for (uint32_t m = 0; m < chains.faces[f].levels.size(); ++m) {
        const auto [i, j] = cornerTexel(c, chains.faces[f].size >> m);
        std::copy(vertexValue[v].begin(), vertexValue[v].end(), chains.at(f, m, i, j));
      }
  return chains;
}

// Level 0: average every shared group and write it back to all its texels.
void shareTexels(const QuadMesh& base, FaceTiles& tiles) {
  std::vector<double> sum(tiles.channels);
  std::vector<float> value(tiles.channels);
  for (const std::vector<SharedTexel>& group : sharedTexelGroups(base, tiles.size)) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (const SharedTexel& s : group)
      for (uint32_t c = 0; c < tiles.channels; ++c) sum[c] += double(tiles.at(s.face, s.i, s.j)[c]);
    for (uint32_t c = 0; c < tiles.channels; ++c) value[c] = float(sum[c] / double(group.size()));
    writeGroup(tiles, group, value.data());
  }
}

}  // namespace cubist
