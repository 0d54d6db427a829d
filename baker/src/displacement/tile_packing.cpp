// Tile sizes by detail, tile geometry words and quantised tile sets (tile_packing.h).
#include "cubist/baker/displacement/tile_packing.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

namespace ds = displacement_sampling;

// The largest distance between face f's fine texels and the bilinear interpolation of every
// `stride`-th of them.
double coarseningError(const FaceTiles& fine, std::size_t f, uint32_t stride, const TileSizeOptions& options) {
  const uint32_t ch = fine.channels;
  double worst = 0.0;
  for (uint32_t j = 0; j <= fine.size; ++j)
    for (uint32_t i = 0; i <= fine.size; ++i) {
      const uint32_t i0 = std::min(i / stride, fine.size / stride - 1) * stride;
      const uint32_t j0 = std::min(j / stride, fine.size / stride - 1) * stride;
      const double fx = double(i - i0) / stride, fy = double(j - j0) / stride;
      const float* a = fine.at(f, i0, j0);
      const float* b = fine.at(f, i0 + stride, j0);
      const float* c = fine.at(f, i0, j0 + stride);
      const float* d = fine.at(f, i0 + stride, j0 + stride);
      const float* t = fine.at(f, i, j);
      double e[3] = {0.0, 0.0, 0.0};
      double e2 = 0.0;
      for (uint32_t k = 0; k < ch; ++k) {
        const double v = (1 - fy) * ((1 - fx) * double(a[k]) + fx * double(b[k])) +
                         fy * ((1 - fx) * double(c[k]) + fx * double(d[k]));
        e[k % 3] = v - double(t[k]);
        e2 += e[k % 3] * e[k % 3];
      }
      if (options.normals && ch == 3) {
        const float* n = options.normals->at(f, i, j);
        const double along = e[0] * double(n[0]) + e[1] * double(n[1]) + e[2] * double(n[2]);
        const double tangential2 = std::max(0.0, e2 - along * along);
        e2 = along * along + options.tangentialShare * options.tangentialShare * tangential2;
      }
      worst = std::max(worst, e2);
    }
  return std::sqrt(worst);
}

}  // namespace

std::vector<uint32_t> chooseTileSizes(const FaceTiles& fine, const TileSizeOptions& options) {
  CUBIST_ASSERT(options.minSize >= 1 && (options.minSize & (options.minSize - 1)) == 0, "sizes are powers of two");
  const std::size_t faces = fine.data.size() / (std::size_t(fine.size + 1) * (fine.size + 1) * fine.channels);
  std::vector<uint32_t> sizes(faces, fine.size);
#pragma omp parallel for schedule(dynamic, 8)
  for (std::size_t f = 0; f < faces; ++f) {
    for (uint32_t r = std::min(options.minSize, fine.size); r < fine.size; r *= 2)
      if (coarseningError(fine, f, fine.size / r, options) <= options.maxError) {
        sizes[f] = r;
        break;
      }
  }
  return sizes;
}

std::vector<uint32_t> packTileGeometry(const QuadMesh& base, const std::vector<uint32_t>& sizes) {
  const std::vector<std::array<uint32_t, 4>> edges = edgeSizes(base, sizes);
  std::vector<uint32_t> words(sizes.size());
  for (std::size_t f = 0; f < sizes.size(); ++f)
    words[f] = ds::cubistPackTile(sizes[f], quadEdgeFlags(base.quads[f]), edges[f][0], edges[f][1], edges[f][2], edges[f][3]);
  return words;
}

namespace {

// One face's run at `exponent`, or nothing when its range needs more than 16 bits or its
// values leave the exactly decodable range.
bool encodeFace(const TileChain& chain, uint32_t ch, int exponent, std::vector<uint32_t>& words, double& largestError,
                std::size_t* values) {
  const double step = std::ldexp(1.0, exponent);
  int64_t lo[3] = {INT64_MAX, INT64_MAX, INT64_MAX}, hi[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
  for (const std::vector<float>& level : chain.levels)
    for (std::size_t k = 0; k < level.size(); ++k) {
      const int64_t q = std::llround(double(level[k]) / step);
      lo[k % ch] = std::min(lo[k % ch], q);
      hi[k % ch] = std::max(hi[k % ch], q);
    }
  int64_t range = 0;
  for (uint32_t c = 0; c < ch; ++c) {
    range = std::max(range, hi[c] - lo[c]);
    if (std::max(std::llabs(lo[c]), std::llabs(hi[c])) + 65536 >= (int64_t(1) << 23)) return false;
  }
  const uint32_t code = range < 16 ? 0u : range < 256 ? 1u : range < 65536 ? 2u : 3u;
  if (code == 3u) return false;
  const uint32_t bits = 4u << code;
  const std::size_t start = words.size();
  words.push_back(ds::cubistTileHeader(code, exponent));
  for (uint32_t c = 0; c < ch; ++c) words.push_back(std::bit_cast<uint32_t>(float(double(lo[c]) * step)));
  std::size_t bit = 0;
  const std::size_t first = words.size();
  for (const std::vector<float>& level : chain.levels)
    for (std::size_t k = 0; k < level.size(); ++k) {
      const int64_t q = std::llround(double(level[k]) / step);
      const uint32_t stored = uint32_t(q - lo[k % ch]);
      if ((bit >> 5) + first >= words.size()) words.push_back(0);
      words[first + (bit >> 5)] |= stored << (bit & 31);
      bit += bits;
      const float decoded = ds::cubistDecodeTexel(float(double(lo[k % ch]) * step), exponent, stored);
      largestError = std::max(largestError, std::fabs(double(decoded) - double(level[k])));
    }
  CUBIST_ASSERT(words.size() - start == ds::cubistTileWords(chain.size, ch, bits), "a run has the words it declares");
  values[code] += bit / bits;
  return true;
}

}  // namespace

EncodedTileSet encodeTileSet(const TileChains& chains, double step) {
  CUBIST_ASSERT(step > 0.0 && std::isfinite(step), "a positive quantisation step");
  EncodedTileSet out;
  out.exponent = std::max(-100, int(std::floor(std::log2(step))));
  for (;; ++out.exponent) {
    CUBIST_ASSERT(out.exponent <= 20, "a grid coarse enough for any finite tile");
    out.set = AssetTileSet{chains.channels, {}, {}};
    out.largestError = 0.0;
    std::fill(std::begin(out.values), std::end(out.values), 0);
    bool fits = true;
    for (const TileChain& chain : chains.faces) {
      out.set.offsets.push_back(uint32_t(out.set.words.size()));
      if (!encodeFace(chain, chains.channels, out.exponent, out.set.words, out.largestError, out.values)) {
        fits = false;
        break;
      }
    }
    if (fits) return out;
  }
}

}  // namespace cubist
