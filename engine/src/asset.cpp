// The .cubist asset schema on top of the chunk container (chunk_file.h): which chunks an
// asset has, how each payload is laid out, and what must hold between them.
//
// Adding a chunk: give it a tag, an encode and a decode function below, one row in kSchema,
// and (when it refers to other chunks) its checks in findInconsistency.
#include "cubist/engine/asset.h"

#include "cubist/engine/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <map>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/chunk_file.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

// Where a payload came from, so that decoders can say what is wrong with it.
class Payload {
public:
  Payload(const Chunk& chunk, const std::string& sourceName)
      : chunk_(chunk), sourceName_(sourceName) {}

  // How many elements of `elementSize` bytes the payload holds; refuses a partial one.
  std::size_t count(std::size_t elementSize, const char* elementName) const {
    if (chunk_.payload.size() % elementSize != 0) {
      fail("size is not a whole number of elements",
           std::to_string(chunk_.payload.size()) + " bytes, each " + elementName + " takes " +
               std::to_string(elementSize));
    }
    return chunk_.payload.size() / elementSize;
  }
  const uint8_t* at(std::size_t byteOffset, std::size_t length) const {
    CUBIST_ASSERT(length <= chunk_.payload.size() && byteOffset <= chunk_.payload.size() - length,
                  "decoders read inside the payload they counted");
    return chunk_.payload.data() + byteOffset;
  }
  std::string_view text() const {
    return {reinterpret_cast<const char*>(chunk_.payload.data()), chunk_.payload.size()};
  }
  const Chunk& chunk() const { return chunk_; }
  const std::string& sourceName() const { return sourceName_; }
  [[noreturn]] void fail(const std::string& what, const std::string& detail) const {
    throwDamaged(sourceName_, "chunk '" + chunk_.tag.str() + "' " + what, detail);
  }

private:
  const Chunk& chunk_;
  const std::string& sourceName_;
};

// ---- BPOS: base mesh positions, 3 x float32 each ----
void encodePositions(const Asset& asset, std::vector<uint8_t>& out) {
  for (const glm::vec3& p : asset.base.positions) {
    appendF32(out, p.x);
    appendF32(out, p.y);
    appendF32(out, p.z);
  }
}
void decodePositions(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(12, "3 x float32 position");
  asset.base.positions.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const uint8_t* p = payload.at(12 * i, 12);
    asset.base.positions[i] = {loadF32(p), loadF32(p + 4), loadF32(p + 8)};
  }
}

// ---- Index arrays: u32 width (2 or 4 bytes), then the values at that width; 2 when every
// value fits, which halves the base mesh's connectivity for all but the largest meshes ----
void encodeIndices(const std::vector<uint32_t>& values, std::vector<uint8_t>& out) {
  const bool narrow = std::all_of(values.begin(), values.end(), [](uint32_t v) { return v <= 0xffffu; });
  appendU32(out, narrow ? 2u : 4u);
  for (const uint32_t v : values) {
    out.push_back(static_cast<uint8_t>(v & 0xffu));
    out.push_back(static_cast<uint8_t>((v >> 8) & 0xffu));
    if (!narrow) {
      out.push_back(static_cast<uint8_t>((v >> 16) & 0xffu));
      out.push_back(static_cast<uint8_t>(v >> 24));
    }
  }
}
// `group` values make one element (4 for quads); `elementName` names it in messages.
std::vector<uint32_t> decodeIndices(const Payload& payload, std::size_t group, const char* elementName) {
  const std::size_t bytes = payload.count(1, "byte");
  if (bytes < 4) payload.fail("has no index width", "expected at least 4 bytes");
  const uint32_t width = loadU32(payload.at(0, 4));
  if (width != 2 && width != 4)
    payload.fail("has an invalid index width", std::to_string(width) + ", expected 2 or 4 bytes");
  if ((bytes - 4) % (group * width) != 0)
    payload.fail("size is not a whole number of elements", std::to_string(bytes - 4) + " bytes after the width, each " +
                                                                elementName + " takes " + std::to_string(group * width));
  std::vector<uint32_t> values((bytes - 4) / width);
  const uint8_t* data = payload.at(4, bytes - 4);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const uint8_t* v = data + i * width;
    values[i] = uint32_t(v[0]) | (uint32_t(v[1]) << 8) | (width == 4 ? (uint32_t(v[2]) << 16) | (uint32_t(v[3]) << 24) : 0u);
  }
  return values;
}

// ---- BQAD: base mesh quads, 4 position indices each ----
void encodeQuads(const Asset& asset, std::vector<uint8_t>& out) {
  std::vector<uint32_t> values;
  values.reserve(4 * asset.base.quads.size());
  for (const auto& quad : asset.base.quads) values.insert(values.end(), quad.begin(), quad.end());
  encodeIndices(values, out);
}
void decodeQuads(const Payload& payload, Asset& asset) {
  const std::vector<uint32_t> values = decodeIndices(payload, 4, "quad");
  asset.base.quads.resize(values.size() / 4);
  for (std::size_t i = 0; i < asset.base.quads.size(); ++i)
    for (std::size_t k = 0; k < 4; ++k) asset.base.quads[i][k] = values[4 * i + k];
}

// ---- BQSQ: per base quad, the polycube surface square it came from ----
void encodeQuadSquare(const Asset& asset, std::vector<uint8_t>& out) { encodeIndices(asset.base.quadSquare, out); }
void decodeQuadSquare(const Payload& payload, Asset& asset) {
  asset.base.quadSquare = decodeIndices(payload, 1, "square index");
}

// ---- META: the metadata JSON object, UTF-8 text without a terminator ----
void encodeMetadata(const Asset& asset, std::vector<uint8_t>& out) {
  out.insert(out.end(), asset.metadataJson.begin(), asset.metadataJson.end());
}
void decodeMetadata(const Payload& payload, Asset& asset) {
  asset.metadataJson = std::string(payload.text());
}

// ---- The displacement chunks: all four or none (Asset::displacement) ----
bool hasDisplacement(const Asset& asset) { return asset.displacement.has_value(); }
AssetDisplacement& displacementOf(Asset& asset) {
  if (!asset.displacement) asset.displacement.emplace();
  return *asset.displacement;
}

// DHDR: u32 mode (0 vector, 1 normal), u32 reserved (0).
void encodeDisplacementHeader(const Asset& asset, std::vector<uint8_t>& out) {
  appendU32(out, static_cast<uint32_t>(asset.displacement->mode));
  appendU32(out, 0);
}
void decodeDisplacementHeader(const Payload& payload, Asset& asset) {
  if (payload.count(8, "header") != 1) payload.fail("has the wrong size", "expected 8 bytes");
  AssetDisplacement& d = displacementOf(asset);
  d.mode = static_cast<DisplacementMode>(loadU32(payload.at(0, 4)));
  if (loadU32(payload.at(4, 4)) != 0) payload.fail("has a reserved field that is not zero", "bytes 4..7");
}

// DTIL: per base quad its geometry word (cubistPackTile).
void encodeTiles(const Asset& asset, std::vector<uint8_t>& out) {
  for (const uint32_t word : asset.displacement->tiles) appendU32(out, word);
}
void decodeTiles(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(4, "uint32 tile word");
  std::vector<uint32_t>& tiles = displacementOf(asset).tiles;
  tiles.resize(count);
  for (std::size_t i = 0; i < count; ++i) tiles[i] = loadU32(payload.at(4 * i, 4));
}

// A tile set: u32 channels, u32 word count, the words. The per-face offsets are derived by
// walking the runs once the tiles are known (tileSetProblem).
void encodeTileSet(const AssetTileSet& set, std::vector<uint8_t>& out) {
  appendU32(out, set.channels);
  appendU32(out, static_cast<uint32_t>(set.words.size()));
  out.reserve(out.size() + 4 * set.words.size());
  for (const uint32_t w : set.words) appendU32(out, w);
}
void decodeTileSet(const Payload& payload, AssetTileSet& set) {
  const std::size_t words = payload.count(4, "uint32 word");
  if (words < 2) payload.fail("has no tile-set header", "expected at least 8 bytes");
  set.channels = loadU32(payload.at(0, 4));
  const uint32_t count = loadU32(payload.at(4, 4));
  if (set.channels != 1 && set.channels != 3)
    payload.fail("has an invalid channel count", std::to_string(set.channels) + ", expected 1 or 3");
  if (uint64_t(count) != words - 2)
    payload.fail("has the wrong size", std::to_string(count) + " words declared, " + std::to_string(words - 2) + " found");
  set.words.resize(count);
  for (std::size_t i = 0; i < count; ++i) set.words[i] = loadU32(payload.at(8 + 4 * i, 4));
}
void encodeDisplacementArray(const Asset& asset, std::vector<uint8_t>& out) {
  encodeTileSet(asset.displacement->displacement, out);
}
void decodeDisplacementArray(const Payload& payload, Asset& asset) {
  decodeTileSet(payload, displacementOf(asset).displacement);
}

// A u64 byte length, then the set encoded as in DMAP; length 0 for none.
void appendSizedSet(const AssetTileSet* set, std::vector<uint8_t>& out) {
  std::vector<uint8_t> bytes;
  if (set) encodeTileSet(*set, bytes);
  const uint64_t size = bytes.size();
  appendU32(out, static_cast<uint32_t>(size & 0xffffffffu));
  appendU32(out, static_cast<uint32_t>(size >> 32));
  out.insert(out.end(), bytes.begin(), bytes.end());
}
// Reads what appendSizedSet wrote at `offset` (advanced past it); `what` names it in messages.
std::optional<AssetTileSet> decodeSizedSet(const Payload& payload, std::size_t& offset, const std::string& what) {
  const std::size_t total = payload.chunk().payload.size();
  if (8 > total - offset)
    payload.fail("is truncated", "no room for the length of " + what + " at byte " + std::to_string(offset));
  const uint8_t* s = payload.at(offset, 8);
  const uint64_t size = uint64_t(loadU32(s)) | (uint64_t(loadU32(s + 4)) << 32);
  offset += 8;
  if (size > total - offset)
    payload.fail("is truncated", what + " needs " + std::to_string(size) + " bytes, " +
                                     std::to_string(total - offset) + " left");
  if (size == 0) return std::nullopt;
  const Chunk& chunk = payload.chunk();
  const Chunk part{chunk.tag, chunk.payload.subspan(offset, std::size_t(size)), chunk.offset};
  AssetTileSet set;
  decodeTileSet(Payload(part, payload.sourceName()), set);
  offset += std::size_t(size);
  return set;
}

// ---- MTGT: morph targets. u32 count; per target u32 name length and the name's bytes;
// then per target u64 byte length and a tile set encoded as in DMAP. ----
bool hasMorphTargets(const Asset& asset) { return !asset.morphTargets.empty(); }
void encodeMorphTargets(const Asset& asset, std::vector<uint8_t>& out) {
  appendU32(out, static_cast<uint32_t>(asset.morphTargets.size()));
  for (const AssetMorphTarget& target : asset.morphTargets) {
    appendU32(out, static_cast<uint32_t>(target.name.size()));
    out.insert(out.end(), target.name.begin(), target.name.end());
  }
  for (const AssetMorphTarget& target : asset.morphTargets) appendSizedSet(&target.displacement, out);
}
void decodeMorphTargets(const Payload& payload, Asset& asset) {
  const std::size_t total = payload.count(1, "byte");
  std::size_t offset = 0;
  const auto need = [&](std::size_t bytes, const char* what) {
    if (bytes > total - offset)
      payload.fail("is truncated", std::string("no room for ") + what + " at byte " +
                                       std::to_string(offset));
  };
  need(4, "the target count");
  const uint32_t count = loadU32(payload.at(0, 4));
  offset = 4;
  if (count == 0 || count > kMaxMorphTargets)
    payload.fail("has an invalid target count",
                 std::to_string(count) + ", expected 1.." + std::to_string(kMaxMorphTargets));
  asset.morphTargets.assign(count, {});
  for (AssetMorphTarget& target : asset.morphTargets) {
    need(4, "a name length");
    const uint32_t length = loadU32(payload.at(offset, 4));
    offset += 4;
    if (length > kMaxMorphTargetName)
      payload.fail("has a target name that is too long", std::to_string(length) + " bytes");
    need(length, "a name");
    target.name.assign(reinterpret_cast<const char*>(payload.at(offset, length)), length);
    offset += length;
  }
  for (AssetMorphTarget& target : asset.morphTargets) {
    std::optional<AssetTileSet> set = decodeSizedSet(payload, offset, "target '" + target.name + "'");
    if (!set) payload.fail("has an empty tile set", "target '" + target.name + "' has no displacement");
    target.displacement = std::move(*set);
  }
  if (offset != total)
    payload.fail("has trailing bytes", std::to_string(total - offset) + " after the last target");
}

// ---- MWGT: per-texel morph weights, after MTGT. u32 count (= MTGT's); per target a u64 byte
// length (0: the target has none) and a 1-channel tile set encoded as in DMAP. ----
bool hasMorphWeights(const Asset& asset) {
  return std::any_of(asset.morphTargets.begin(), asset.morphTargets.end(),
                     [](const AssetMorphTarget& t) { return t.weights.has_value(); });
}
void encodeMorphWeights(const Asset& asset, std::vector<uint8_t>& out) {
  appendU32(out, static_cast<uint32_t>(asset.morphTargets.size()));
  for (const AssetMorphTarget& target : asset.morphTargets)
    appendSizedSet(target.weights ? &*target.weights : nullptr, out);
}
void decodeMorphWeights(const Payload& payload, Asset& asset) {
  const std::size_t total = payload.count(1, "byte");
  if (asset.morphTargets.empty())
    payload.fail("comes before chunk 'MTGT' or without it", "the weights belong to its morph targets");
  if (total < 4) payload.fail("is truncated", "no room for the target count");
  const uint32_t count = loadU32(payload.at(0, 4));
  if (count != asset.morphTargets.size())
    payload.fail("has the wrong target count", std::to_string(count) + ", chunk 'MTGT' has " +
                                                   std::to_string(asset.morphTargets.size()));
  std::size_t offset = 4;
  for (AssetMorphTarget& target : asset.morphTargets)
    target.weights = decodeSizedSet(payload, offset, "the weights of target '" + target.name + "'");
  if (offset != total)
    payload.fail("has trailing bytes", std::to_string(total - offset) + " after the last target");
}

// ---- PBND: per base quad 14 x float32: displacement box min, max, bare cone, displaced cone ----
bool hasPatchBounds(const Asset& asset) { return !asset.patchBounds.empty(); }
void encodePatchBounds(const Asset& asset, std::vector<uint8_t>& out) {
  for (const AssetPatchBounds& b : asset.patchBounds) {
    for (int k = 0; k < 3; ++k) appendF32(out, b.displacementMin[k]);
    for (int k = 0; k < 3; ++k) appendF32(out, b.displacementMax[k]);
    for (int k = 0; k < 4; ++k) appendF32(out, b.bareCone[k]);
    for (int k = 0; k < 4; ++k) appendF32(out, b.displacedCone[k]);
  }
}
void decodePatchBounds(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(56, "patch bound (14 x float32)");
  asset.patchBounds.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const uint8_t* p = payload.at(56 * i, 56);
    AssetPatchBounds& b = asset.patchBounds[i];
    for (int k = 0; k < 3; ++k) b.displacementMin[k] = loadF32(p + 4 * k);
    for (int k = 0; k < 3; ++k) b.displacementMax[k] = loadF32(p + 12 + 4 * k);
    for (int k = 0; k < 4; ++k) b.bareCone[k] = loadF32(p + 24 + 4 * k);
    for (int k = 0; k < 4; ++k) b.displacedCone[k] = loadF32(p + 40 + 4 * k);
  }
}

// ---- HEAT: heat maps. u32 count (kHeatMeasures); per measure, in HeatMeasure order, a u64
// byte length and a 1-channel tile set encoded as in DMAP. ----
bool hasHeatMaps(const Asset& asset) { return asset.heatMaps.has_value(); }
void encodeHeatMaps(const Asset& asset, std::vector<uint8_t>& out) {
  appendU32(out, static_cast<uint32_t>(kHeatMeasures));
  for (const AssetTileSet& set : asset.heatMaps->sets) appendSizedSet(&set, out);
}
void decodeHeatMaps(const Payload& payload, Asset& asset) {
  const std::size_t total = payload.count(1, "byte");
  if (total < 4) payload.fail("is truncated", "no room for the measure count");
  const uint32_t count = loadU32(payload.at(0, 4));
  if (count != kHeatMeasures)
    payload.fail("has the wrong measure count", std::to_string(count) + ", expected " + std::to_string(kHeatMeasures));
  asset.heatMaps.emplace();
  std::size_t offset = 4;
  for (std::size_t m = 0; m < kHeatMeasures; ++m) {
    const std::string name = std::string("the ") + heatMeasureName(HeatMeasure(m)) + " heat map";
    std::optional<AssetTileSet> set = decodeSizedSet(payload, offset, name);
    if (!set) payload.fail("has an empty tile set", name + " has none");
    asset.heatMaps->sets[m] = std::move(*set);
  }
  if (offset != total)
    payload.fail("has trailing bytes", std::to_string(total - offset) + " after the last heat map");
}

// ---- PCUB: where the base faces lie on P. u32 vertex count, u32 square count, then 3 x f32
// per base vertex (its point on P), then 3 x i32 per square (its filled cell). ----
bool hasPolycube(const Asset& asset) { return asset.polycube.has_value(); }
void encodePolycube(const Asset& asset, std::vector<uint8_t>& out) {
  const AssetPolycube& p = *asset.polycube;
  appendU32(out, static_cast<uint32_t>(p.positions.size()));
  appendU32(out, static_cast<uint32_t>(p.squareCell.size()));
  for (const glm::vec3& x : p.positions)
    for (int k = 0; k < 3; ++k) appendF32(out, x[k]);
  for (const glm::ivec3& c : p.squareCell)
    for (int k = 0; k < 3; ++k) appendU32(out, static_cast<uint32_t>(c[k]));
}
void decodePolycube(const Payload& payload, Asset& asset) {
  const std::size_t words = payload.count(4, "uint32 word");
  if (words < 2) payload.fail("is truncated", "no room for the vertex and square counts");
  const uint64_t vertices = loadU32(payload.at(0, 4)), squares = loadU32(payload.at(4, 4));
  if (2 + 3 * vertices + 3 * squares != words)
    payload.fail("has the wrong size", std::to_string(words - 2) + " words for " + std::to_string(vertices) +
                                           " vertices and " + std::to_string(squares) + " squares");
  AssetPolycube& p = asset.polycube.emplace();
  p.positions.resize(std::size_t(vertices));
  p.squareCell.resize(std::size_t(squares));
  for (std::size_t v = 0; v < p.positions.size(); ++v) {
    const uint8_t* x = payload.at(8 + 12 * v, 12);
    p.positions[v] = {loadF32(x), loadF32(x + 4), loadF32(x + 8)};
  }
  const std::size_t cells = 8 + 12 * p.positions.size();
  for (std::size_t q = 0; q < p.squareCell.size(); ++q) {
    const uint8_t* c = payload.at(cells + 12 * q, 12);
    p.squareCell[q] = {int32_t(loadU32(c)), int32_t(loadU32(c + 4)), int32_t(loadU32(c + 8))};
  }
}

// ---- PANT: per-texel paint. u32 resolution R, u32 face count, per face u32 1 (stored) or 0
// (none), then (R + 1)^2 RGBA8 words per stored face in face order. ----
bool hasPaint(const Asset& asset) { return asset.paint.has_value(); }
void encodePaint(const Asset& asset, std::vector<uint8_t>& out) {
  const AssetPaint& p = *asset.paint;
  appendU32(out, p.resolution);
  appendU32(out, static_cast<uint32_t>(p.faceOffset.size()));
  for (const uint32_t offset : p.faceOffset) appendU32(out, offset == paint_sampling::kCubistNoPaint ? 0u : 1u);
  for (const uint32_t offset : p.faceOffset) {
    if (offset == paint_sampling::kCubistNoPaint) continue;
    for (uint32_t t = 0; t < p.texelsPerFace(); ++t) appendU32(out, p.texels[offset + t]);
  }
}
void decodePaint(const Payload& payload, Asset& asset) {
  namespace ps = paint_sampling;
  const std::size_t words = payload.count(4, "uint32 word");
  if (words < 2) payload.fail("is truncated", "no room for the resolution and face count");
  AssetPaint& p = asset.paint.emplace();
  p.resolution = loadU32(payload.at(0, 4));
  const uint32_t faces = loadU32(payload.at(4, 4));
  if (p.resolution < ps::kCubistPaintMinResolution || p.resolution > ps::kCubistPaintMaxResolution ||
      !std::has_single_bit(p.resolution))
    payload.fail("has an invalid resolution", std::to_string(p.resolution) + ", expected a power of two in " +
                                                  std::to_string(ps::kCubistPaintMinResolution) + ".." +
                                                  std::to_string(ps::kCubistPaintMaxResolution));
  if (faces > words - 2) payload.fail("is truncated", "no room for the flags of " + std::to_string(faces) + " faces");
  p.faceOffset.assign(faces, ps::kCubistNoPaint);
  uint64_t stored = 0;
  for (uint32_t f = 0; f < faces; ++f) {
    const uint32_t flag = loadU32(payload.at(8 + 4 * std::size_t(f), 4));
    if (flag > 1) payload.fail("has an invalid face flag", "face " + std::to_string(f) + ": " + std::to_string(flag) + ", expected 0 or 1");
    if (flag == 1) p.faceOffset[f] = static_cast<uint32_t>(p.texelsPerFace() * stored++);
  }
  if (stored * p.texelsPerFace() != words - 2 - faces)
    payload.fail("has the wrong size", std::to_string(words - 2 - faces) + " texel words for " +
                                           std::to_string(stored) + " painted faces of " +
                                           std::to_string(p.texelsPerFace()) + " texels");
  p.texels.resize(std::size_t(words - 2 - faces));
  for (std::size_t t = 0; t < p.texels.size(); ++t) p.texels[t] = loadU32(payload.at(4 * (2 + faces + t), 4));
}

struct ChunkSchema {
  ChunkTag tag;
  const char* contents;  // for messages
  bool required;
  void (*encode)(const Asset&, std::vector<uint8_t>&);
  void (*decode)(const Payload&, Asset&);
  // Optional chunks: whether the asset has them (written only then), and the group of
  // chunks that come all together or not at all.
  bool (*present)(const Asset&);
  const char* group;
};

// In file order. Tags not listed here are skipped by readers (after their checksum).
constexpr ChunkSchema kSchema[] = {
    {chunkTag("META"), "metadata", true, encodeMetadata, decodeMetadata, nullptr, nullptr},
    {chunkTag("BPOS"), "base mesh positions", true, encodePositions, decodePositions, nullptr, nullptr},
    {chunkTag("BQAD"), "base mesh quads", true, encodeQuads, decodeQuads, nullptr, nullptr},
    {chunkTag("BQSQ"), "base quad squares", true, encodeQuadSquare, decodeQuadSquare, nullptr, nullptr},
    {chunkTag("DHDR"), "displacement mode", false, encodeDisplacementHeader,
     decodeDisplacementHeader, hasDisplacement, "displacement"},
    {chunkTag("DTIL"), "displacement tile sizes", false, encodeTiles, decodeTiles,
     hasDisplacement, "displacement"},
    {chunkTag("DMAP"), "displacement tiles", false, encodeDisplacementArray,
     decodeDisplacementArray, hasDisplacement, "displacement"},
    {chunkTag("MTGT"), "morph targets", false, encodeMorphTargets, decodeMorphTargets,
     hasMorphTargets, nullptr},
    {chunkTag("MWGT"), "per-texel morph weights", false, encodeMorphWeights, decodeMorphWeights,
     hasMorphWeights, nullptr},
    {chunkTag("PBND"), "patch bounds", false, encodePatchBounds, decodePatchBounds, hasPatchBounds, nullptr},
    {chunkTag("HEAT"), "heat maps", false, encodeHeatMaps, decodeHeatMaps, hasHeatMaps, nullptr},
    {chunkTag("PCUB"), "base faces on the polycube", false, encodePolycube, decodePolycube, hasPolycube, nullptr},
    {chunkTag("PANT"), "paint", false, encodePaint, decodePaint, hasPaint, nullptr},
};

std::string formatFloat(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", static_cast<double>(v));
  return text;
}

std::string formatVec3(const glm::vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "%g, %g, %g", static_cast<double>(p.x),
                static_cast<double>(p.y), static_cast<double>(p.z));
  return text;
}

struct Problem {
  std::string what;
  std::string detail;
};

std::optional<Problem> metadataProblem(const std::string& text) {
  // nlohmann's lexer takes a NUL byte for the end of the input, so "{}\0anything" would pass.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    return Problem{"metadata is not valid JSON", "NUL byte at offset " + std::to_string(nul)};
  }
  // accept() validates without building a document, so deep nesting costs no recursion.
  if (!nlohmann::json::accept(text.begin(), text.end())) {
    std::string reason = "not valid JSON";
    try {  // parsed again only for the parser's account of where it went wrong
      const nlohmann::json document = nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& error) {
      const std::string_view message = error.what();  // "[json.exception...] parse error..."
      const std::size_t prefix = message.find("] ");
      reason = message.substr(prefix == std::string_view::npos ? 0 : prefix + 2, 160);
    }
    return Problem{"metadata is not valid JSON", reason};
  }
  // Valid JSON is not empty, and its first character says what the top-level value is.
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (text[first] != '{') {
    return Problem{"metadata is not a JSON object",
                   "it starts with '" + text.substr(first, 1) + "'"};
  }
  return std::nullopt;
}

// The values a set's texels must decode to, where it has a range.
struct ValueRange {
  float low, high;
};

// Every run of `set` over the tiles: header, finite biases on the set's grid, a width and a
// range that decode exactly; fills set.offsets. With `range`: every decoded value within it.
std::optional<Problem> tileSetProblem(AssetTileSet& set, const std::vector<uint32_t>& tiles, const std::string& name,
                                      uint32_t channels, std::optional<ValueRange> range) {
  namespace ds = displacement_sampling;
  if (set.channels != channels)
    return Problem{name + " has the wrong channel count",
                   std::to_string(set.channels) + ", expected " + std::to_string(channels)};
  set.offsets.assign(tiles.size(), 0);
  std::size_t at = 0;
  for (std::size_t f = 0; f < tiles.size(); ++f) {
    const std::string where = name + ", tile " + std::to_string(f);
    const ds::CubistTile tile = ds::cubistUnpackTile(tiles[f]);
    if (1 + std::size_t(channels) > set.words.size() - std::min(at, set.words.size()))
      return Problem{where + " is truncated", "no room for its header at word " + std::to_string(at)};
    const uint32_t header = set.words[at];
    if ((header & 3u) == 3u || (header & ~0xff03u) != 0)
      return Problem{where + " has an invalid header", hex(header)};
    const uint32_t bits = ds::cubistTileValueBits(header);
    const int exponent = ds::cubistTileExponent(header);
    if (exponent < -100 || exponent > 20)
      return Problem{where + " has an invalid quantisation step", "2^" + std::to_string(exponent)};
    const uint32_t words = ds::cubistTileWords(tile.size, channels, bits);
    if (words > set.words.size() - at)
      return Problem{where + " is truncated", std::to_string(words) + " words needed, " +
                                                  std::to_string(set.words.size() - at) + " left"};
    const double step = std::ldexp(1.0, exponent);
    for (uint32_t c = 0; c < channels; ++c) {
      const float bias = std::bit_cast<float>(set.words[at + 1 + c]);
      const double k = double(bias) / step;
      if (!std::isfinite(bias) || k != std::floor(k) || std::fabs(k) + std::ldexp(1.0, int(bits)) >= 8388608.0)
        return Problem{where + " has a bias off its quantisation grid", "channel " + std::to_string(c)};
      if (range) {
        const double most = double(bias) + step * (std::ldexp(1.0, int(bits)) - 1.0);
        if (bias < range->low || (most > double(range->high) && tile.size > 0)) {
          // The grid may reach past 1; the stored values may not: decode them.
          for (uint32_t m = 0; m < tile.levels; ++m) {
            const uint32_t r = tile.size >> m;
            for (uint32_t j = 0; j <= r; ++j)
              for (uint32_t i = 0; i <= r; ++i) {
                uint32_t word = 0, shift = 0;
                ds::cubistTexelAddress(tile.size, channels, bits, m, i, j, c, word, shift);
                const uint32_t q = (set.words[at + 1 + channels + word] >> shift) & ((1u << bits) - 1u);
                const float v = ds::cubistDecodeTexel(bias, exponent, q);
                if (!(v >= range->low && v <= range->high))
                  return Problem{where + " holds a value outside [" + formatFloat(range->low) + ", " +
                                     formatFloat(range->high) + "]",
                                 "level " + std::to_string(m) + ", texel " + std::to_string(i) + ", " +
                                     std::to_string(j) + " = " + std::to_string(v)};
              }
          }
        }
      }
    }
    set.offsets[f] = static_cast<uint32_t>(at);
    at += words;
  }
  if (at != set.words.size())
    return Problem{name + " has trailing words", std::to_string(set.words.size() - at) + " after the last tile"};
  return std::nullopt;
}

std::optional<Problem> displacementProblem(Asset& asset) {
  namespace ds = displacement_sampling;
  AssetDisplacement& d = *asset.displacement;
  if (d.mode != DisplacementMode::Vector && d.mode != DisplacementMode::Normal)
    return Problem{"displacement mode is unknown",
                   std::to_string(static_cast<uint32_t>(d.mode)) + ", expected 0 or 1"};
  if (d.tiles.size() != asset.base.quads.size())
    return Problem{"displacement tiles do not match the quads",
                   std::to_string(d.tiles.size()) + " tiles for " +
                       std::to_string(asset.base.quads.size()) + " quads"};
  // Each edge's resolution is the smaller of its two faces' (displacement_sampling.h).
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edgeSize;
  for (std::size_t f = 0; f < d.tiles.size(); ++f) {
    const uint32_t word = d.tiles[f];
    const std::string name = "displacement tile " + std::to_string(f);
    const uint32_t log2Size = word & 7u;
    if (log2Size < 2 || log2Size > 6 || (word >> 20) != 0 || (word & 0x80u) != 0)
      return Problem{name + " is invalid", hex(word) + ": a size of 4..64 and no stray bits"};
    const ds::CubistTile tile = d.tile(uint32_t(f));
    if (tile.edgeFlags != quadEdgeFlags(asset.base.quads[f]))
      return Problem{name + " has the wrong edge flags",
                     hex(tile.edgeFlags) + ", the quad's vertex ids give " + hex(quadEdgeFlags(asset.base.quads[f]))};
    for (int k = 0; k < 4; ++k) {
      const uint32_t a = asset.base.quads[f][std::size_t(k)], b = asset.base.quads[f][std::size_t((k + 1) % 4)];
      auto [it, first] = edgeSize.emplace(std::pair(std::min(a, b), std::max(a, b)), tile.size);
      if (!first) it->second = std::min(it->second, tile.size);
    }
  }
  for (std::size_t f = 0; f < d.tiles.size(); ++f) {
    const ds::CubistTile tile = d.tile(uint32_t(f));
    for (int k = 0; k < 4; ++k) {
      const uint32_t a = asset.base.quads[f][std::size_t(k)], b = asset.base.quads[f][std::size_t((k + 1) % 4)];
      const uint32_t expected = edgeSize.at(std::pair(std::min(a, b), std::max(a, b)));
      if (ds::cubistTileEdgeSize(tile, k) != expected)
        return Problem{"displacement tile " + std::to_string(f) + " has the wrong size on edge " + std::to_string(k),
                       std::to_string(ds::cubistTileEdgeSize(tile, k)) + ", the smaller face's is " +
                           std::to_string(expected)};
    }
  }
  return tileSetProblem(d.displacement, d.tiles, "displacement",
                        d.mode == DisplacementMode::Vector ? 3u : 1u, std::nullopt);
}

std::optional<Problem> morphTargetProblem(Asset& asset) {
  if (asset.morphTargets.size() > kMaxMorphTargets)
    return Problem{"too many morph targets", std::to_string(asset.morphTargets.size()) +
                                                 ", at most " + std::to_string(kMaxMorphTargets)};
  if (!asset.displacement || asset.displacement->mode != DisplacementMode::Vector)
    return Problem{"morph targets need vector displacement",
                   asset.displacement ? "the displacement is along the normal" : "the asset has none"};
  const std::vector<uint32_t>& tiles = asset.displacement->tiles;
  for (std::size_t t = 0; t < asset.morphTargets.size(); ++t) {
    AssetMorphTarget& target = asset.morphTargets[t];
    const std::string name = "morph target " + std::to_string(t);
    if (target.name.empty() || target.name.size() > kMaxMorphTargetName)
      return Problem{name + " has an invalid name", std::to_string(target.name.size()) + " bytes"};
    for (const char c : target.name)
      if (c == '=' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        return Problem{name + " has an invalid name",
                       "it holds the byte " + hex(static_cast<unsigned char>(c))};
    for (std::size_t u = 0; u < t; ++u)
      if (asset.morphTargets[u].name == target.name)
        return Problem{"morph target name '" + target.name + "' appears twice",
                       "targets " + std::to_string(u) + " and " + std::to_string(t)};
    if (std::optional<Problem> p =
            tileSetProblem(target.displacement, tiles, "morph target '" + target.name + "'", 3u, std::nullopt))
      return p;
    if (target.weights) {
      if (std::optional<Problem> p =
              tileSetProblem(*target.weights, tiles, "morph target '" + target.name + "' weights", 1u,
                             ValueRange{0.0f, 1.0f}))
        return p;
    }
  }
  return std::nullopt;
}

// What must hold in every asset, whoever wrote it.
// One bound per quad, finite, boxes ordered, cones with unit axes (or none); a damaged bound
// would make the runtime skip a visible patch.
std::optional<Problem> patchBoundsProblem(const Asset& asset) {
  if (asset.patchBounds.size() != asset.base.quads.size())
    return Problem{"patch bounds do not match the quads", std::to_string(asset.patchBounds.size()) + " bounds for " +
                                                              std::to_string(asset.base.quads.size()) + " quads"};
  for (std::size_t f = 0; f < asset.patchBounds.size(); ++f) {
    const AssetPatchBounds& b = asset.patchBounds[f];
    const std::string where = "patch bound " + std::to_string(f);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(b.displacementMin[k]) || !std::isfinite(b.displacementMax[k]) ||
          !(b.displacementMin[k] <= b.displacementMax[k]))
        return Problem{where + " has an invalid displacement box",
                       formatVec3(b.displacementMin) + " to " + formatVec3(b.displacementMax)};
    for (const glm::vec4& cone : {b.bareCone, b.displacedCone}) {
      const float axis = std::sqrt(cone.x * cone.x + cone.y * cone.y + cone.z * cone.z);
      if (!std::isfinite(axis) || !std::isfinite(cone.w) || !(cone.w >= 0.0f) ||
          (cone.w < 1.0f && std::fabs(axis - 1.0f) > 1e-4f))
        return Problem{where + " has an invalid normal cone",
                       "axis " + formatVec3(glm::vec3(cone)) + ", sine " + std::to_string(cone.w)};
    }
  }
  return std::nullopt;
}

// Heat maps: on the displacement's tiles, one channel each, every value in its measure's range.
std::optional<Problem> heatMapProblem(Asset& asset) {
  if (!asset.displacement)
    return Problem{"heat maps need displacement", "they lie on its tiles, and the asset has none"};
  for (std::size_t m = 0; m < kHeatMeasures; ++m)
    if (std::optional<Problem> p = tileSetProblem(asset.heatMaps->sets[m], asset.displacement->tiles,
                                                  std::string(heatMeasureName(HeatMeasure(m))) + " heat map", 1u,
                                                  ValueRange{kHeatRangeLow[m], kHeatRangeHigh[m]}))
      return p;
  return std::nullopt;
}

// P's points: one per base vertex, finite; a cell for every square the quads name.
std::optional<Problem> polycubeProblem(const Asset& asset) {
  const AssetPolycube& p = *asset.polycube;
  if (p.positions.size() != asset.base.positions.size())
    return Problem{"polycube points do not match the base vertices", std::to_string(p.positions.size()) + " points for " +
                                                                         std::to_string(asset.base.positions.size()) + " vertices"};
  for (std::size_t v = 0; v < p.positions.size(); ++v)
    if (!std::isfinite(p.positions[v].x) || !std::isfinite(p.positions[v].y) || !std::isfinite(p.positions[v].z))
      return Problem{"polycube point " + std::to_string(v) + " is not finite", formatVec3(p.positions[v])};
  for (std::size_t q = 0; q < asset.base.quadSquare.size(); ++q)
    if (asset.base.quadSquare[q] >= p.squareCell.size())
      return Problem{"base quad " + std::to_string(q) + " names a square the polycube chunk lacks",
                     "square " + std::to_string(asset.base.quadSquare[q]) + ", the chunk has " +
                         std::to_string(p.squareCell.size()) + " cells"};
  return std::nullopt;
}

// Paint: one flag per quad, and every texel that lies on an edge or a vertex holds the word of
// every other face's texel at the same point (paint_sampling.h, "Shared texels").
std::optional<Problem> paintProblem(const Asset& asset) {
  const AssetPaint& p = *asset.paint;
  if (p.faceOffset.size() != asset.base.quads.size())
    return Problem{"paint does not match the quads", std::to_string(p.faceOffset.size()) + " faces for " +
                                                         std::to_string(asset.base.quads.size()) + " quads"};
  const std::vector<uint32_t> owners = paintTexelOwners(asset.base, p.resolution);
  const uint32_t perFace = p.texelsPerFace(), row = p.resolution + 1;
  for (std::size_t t = 0; t < owners.size(); ++t) {
    if (owners[t] == t) continue;
    const auto word = [&](std::size_t g) { return paintWord(p, uint32_t(g / perFace), uint32_t(g % perFace % row), uint32_t(g % perFace / row)); };
    if (word(t) != word(owners[t]))
      return Problem{"paint differs across a shared edge or vertex",
                     "face " + std::to_string(t / perFace) + " texel " + std::to_string(t % perFace % row) + ", " +
                         std::to_string(t % perFace / row) + " holds " + hex(word(t)) + ", face " +
                         std::to_string(owners[t] / perFace) + " holds " + hex(word(owners[t])) + " at the same point"};
  }
  return std::nullopt;
}

std::optional<Problem> findInconsistency(Asset& asset) {
  const AssetBaseMesh& base = asset.base;
  for (std::size_t i = 0; i < base.positions.size(); ++i) {
    const glm::vec3& p = base.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return Problem{"base mesh position " + std::to_string(i) + " is not finite", formatVec3(p)};
    }
  }
  for (std::size_t i = 0; i < base.quads.size(); ++i) {
    for (const uint32_t v : base.quads[i]) {
      if (v >= base.positions.size()) {
        return Problem{"base mesh quad " + std::to_string(i) + " refers to a missing position",
                       "index " + std::to_string(v) + ", the mesh has " +
                           std::to_string(base.positions.size()) + " positions"};
      }
    }
  }
  if (base.quadSquare.size() != base.quads.size()) {
    return Problem{"base quad squares do not match the quads",
                   std::to_string(base.quadSquare.size()) + " squares for " +
                       std::to_string(base.quads.size()) + " quads"};
  }
  if (asset.displacement) {
    if (std::optional<Problem> problem = displacementProblem(asset)) return problem;
  }
  if (!asset.morphTargets.empty()) {
    if (std::optional<Problem> problem = morphTargetProblem(asset)) return problem;
  }
  if (!asset.patchBounds.empty()) {
    if (std::optional<Problem> problem = patchBoundsProblem(asset)) return problem;
  }
  if (asset.heatMaps) {
    if (std::optional<Problem> problem = heatMapProblem(asset)) return problem;
  }
  if (asset.polycube) {
    if (std::optional<Problem> problem = polycubeProblem(asset)) return problem;
  }
  if (asset.paint) {
    if (std::optional<Problem> problem = paintProblem(asset)) return problem;
  }
  return metadataProblem(asset.metadataJson);
}

[[noreturn]] void throwSystem(const std::filesystem::path& path, const char* what, int error) {
  throw InputError(path.string() + ": cannot " + what + " (" + std::strerror(error) + ")");
}

std::vector<uint8_t> readWholeFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throwSystem(path, "open the asset", errno);
  struct ::stat info {};
  const bool statted = ::fstat(fd, &info) == 0;
  if (!statted || !S_ISREG(info.st_mode)) {
    const int error = !statted ? errno : S_ISDIR(info.st_mode) ? EISDIR : EINVAL;
    ::close(fd);
    throwSystem(path, "read the asset", error);
  }
  std::vector<uint8_t> bytes(static_cast<std::size_t>(info.st_size));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;  // 0: the file shrank while we read it
      ::close(fd);
      throwSystem(path, "read the asset", error);
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return bytes;
}

}  // namespace

const char* heatMeasureName(HeatMeasure measure) {
  switch (measure) {
    case HeatMeasure::Angle: return "angle";
    case HeatMeasure::Area: return "area";
    case HeatMeasure::Distance: return "distance";
  }
  return "unknown";
}

std::vector<uint8_t> encodeAsset(const Asset& asset) {
  Asset checked = asset;  // the checks derive the tile sets' offsets
  const std::optional<Problem> problem = findInconsistency(checked);
  CUBIST_ASSERT(!problem, problem ? (problem->what + " (" + problem->detail + ")").c_str() : "");
  ChunkWriter writer;
  std::vector<uint8_t> payload;
  for (const ChunkSchema& schema : kSchema) {
    if (schema.present && !schema.present(asset)) continue;
    payload.clear();
    schema.encode(asset, payload);
    writer.add(schema.tag, payload);
  }
  return writer.finish(kAssetFormatVersion);
}

Asset decodeAsset(std::span<const uint8_t> bytes, const std::string& sourceName) {
  const std::vector<Chunk> chunks = parseChunkFile(bytes, sourceName, kAssetFormatVersion);
  Asset asset;
  std::optional<uint32_t> seenAt[std::size(kSchema)];
  for (uint32_t index = 0; index < chunks.size(); ++index) {
    const Chunk& chunk = chunks[index];
    const auto* schema = std::find_if(std::begin(kSchema), std::end(kSchema),
                                      [&](const ChunkSchema& s) { return s.tag == chunk.tag; });
    if (schema == std::end(kSchema)) continue;  // written by a newer baker: not ours to read
    std::optional<uint32_t>& seen = seenAt[schema - std::begin(kSchema)];
    if (seen) {
      throwDamaged(sourceName, "chunk '" + chunk.tag.str() + "' appears twice",
                   "chunks #" + std::to_string(*seen) + " and #" + std::to_string(index));
    }
    seen = index;
    schema->decode(Payload(chunk, sourceName), asset);
  }
  for (std::size_t i = 0; i < std::size(kSchema); ++i) {
    if (kSchema[i].required && !seenAt[i]) {
      throwDamaged(sourceName, "chunk '" + kSchema[i].tag.str() + "' is missing",
                   std::string("it holds the ") + kSchema[i].contents);
    }
  }
  for (std::size_t i = 0; i < std::size(kSchema); ++i) {  // a group comes whole or not at all
    if (!kSchema[i].group || seenAt[i]) continue;
    for (std::size_t j = 0; j < std::size(kSchema); ++j) {
      if (seenAt[j] && kSchema[j].group && std::string_view(kSchema[j].group) == kSchema[i].group)
        throwDamaged(sourceName, "chunk '" + kSchema[i].tag.str() + "' is missing",
                     std::string("it holds the ") + kSchema[i].contents + ", and chunk '" +
                         kSchema[j].tag.str() + "' needs it");
    }
  }
  if (const std::optional<Problem> problem = findInconsistency(asset)) {
    throwDamaged(sourceName, problem->what, problem->detail);
  }
  return asset;
}

Asset readAsset(const std::filesystem::path& path) {
  return decodeAsset(readWholeFile(path), path.string());
}

void writeAsset(const std::filesystem::path& path, const Asset& asset) {
  writeFileAtomically(path, encodeAsset(asset));
}

}  // namespace cubist
