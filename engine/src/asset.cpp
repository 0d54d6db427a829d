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
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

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

// ---- BQAD: base mesh quads, 4 x uint32 position indices each ----
void encodeQuads(const Asset& asset, std::vector<uint8_t>& out) {
  for (const auto& quad : asset.base.quads) {
    for (const uint32_t v : quad) appendU32(out, v);
  }
}
void decodeQuads(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(16, "4 x uint32 quad");
  asset.base.quads.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const uint8_t* q = payload.at(16 * i, 16);
    for (std::size_t k = 0; k < 4; ++k) asset.base.quads[i][k] = loadU32(q + 4 * k);
  }
}

// ---- BQSQ: per base quad, the polycube surface square it came from, uint32 each ----
void encodeQuadSquare(const Asset& asset, std::vector<uint8_t>& out) {
  for (const uint32_t square : asset.base.quadSquare) appendU32(out, square);
}
void decodeQuadSquare(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(4, "uint32 square index");
  asset.base.quadSquare.resize(count);
  for (std::size_t i = 0; i < count; ++i) asset.base.quadSquare[i] = loadU32(payload.at(4 * i, 4));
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

// DHDR: u32 mode (0 vector, 1 normal), u32 tile size R.
void encodeDisplacementHeader(const Asset& asset, std::vector<uint8_t>& out) {
  appendU32(out, static_cast<uint32_t>(asset.displacement->mode));
  appendU32(out, asset.displacement->tileSize);
}
void decodeDisplacementHeader(const Payload& payload, Asset& asset) {
  if (payload.count(8, "header") != 1) payload.fail("has the wrong size", "expected 8 bytes");
  AssetDisplacement& d = displacementOf(asset);
  d.mode = static_cast<DisplacementMode>(loadU32(payload.at(0, 4)));
  d.tileSize = loadU32(payload.at(4, 4));
}

// DTIL: per base quad one tile record, 8 x u32 in DisplacementTile's order.
void encodeTiles(const Asset& asset, std::vector<uint8_t>& out) {
  for (const DisplacementTile& tile : asset.displacement->tiles) {
    for (const uint32_t word : {tile.layer, tile.slot, tile.size, tile.levels, tile.edgeFlags,
                                tile.layerSize, tile.offsetX, tile.offsetY})
      appendU32(out, word);
  }
}
void decodeTiles(const Payload& payload, Asset& asset) {
  const std::size_t count = payload.count(32, "8 x uint32 tile record");
  std::vector<DisplacementTile>& tiles = displacementOf(asset).tiles;
  tiles.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const uint8_t* w = payload.at(32 * i, 32);
    tiles[i] = {loadU32(w),      loadU32(w + 4),  loadU32(w + 8),  loadU32(w + 12),
                loadU32(w + 16), loadU32(w + 20), loadU32(w + 24), loadU32(w + 28)};
  }
}

// DMAP / NMAP: u32 layer size, u32 layers, u32 channels, u32 levels, then every level's
// halves (u16) back to back, level 0 first, in AssetTextureArray's order.
constexpr uint32_t kMaxLayerSize = 4096;
constexpr uint32_t kMaxLayers = 2048;

uint32_t levelCountFor(uint32_t layerSize) {
  uint32_t levels = 1;
  while ((layerSize >> levels) != 0) ++levels;
  return levels;
}

void encodeTextureArray(const AssetTextureArray& array, std::vector<uint8_t>& out) {
  appendU32(out, array.layerSize);
  appendU32(out, array.layers);
  appendU32(out, array.channels);
  appendU32(out, static_cast<uint32_t>(array.levels.size()));
  std::size_t total = 0;
  for (const auto& level : array.levels) total += level.size();
  out.reserve(out.size() + 2 * total);
  for (const auto& level : array.levels) {
    for (const uint16_t h : level) {
      out.push_back(static_cast<uint8_t>(h & 0xffu));
      out.push_back(static_cast<uint8_t>(h >> 8));
    }
  }
}
void decodeTextureArray(const Payload& payload, AssetTextureArray& array) {
  const std::size_t bytes = payload.count(2, "half float");
  if (bytes < 8) payload.fail("has no texture header", "expected at least 16 bytes");
  const uint8_t* h = payload.at(0, 16);
  array.layerSize = loadU32(h);
  array.layers = loadU32(h + 4);
  array.channels = loadU32(h + 8);
  const uint32_t levels = loadU32(h + 12);
  const uint32_t size = array.layerSize;
  if (size == 0 || size > kMaxLayerSize || (size & (size - 1)) != 0)
    payload.fail("has an invalid layer size",
                 std::to_string(size) + ", expected a power of two up to 4096");
  if (array.layers == 0 || array.layers > kMaxLayers)
    payload.fail("has an invalid layer count", std::to_string(array.layers) + ", expected 1..2048");
  if (array.channels != 1 && array.channels != 3)
    payload.fail("has an invalid channel count", std::to_string(array.channels) + ", expected 1 or 3");
  if (levels != levelCountFor(size))
    payload.fail("does not hold a full mip chain",
                 std::to_string(levels) + " levels for layers " + std::to_string(size) + " wide");
  uint64_t expected = 0;
  for (uint32_t m = 0; m < levels; ++m)
    expected += uint64_t(array.layers) * (size >> m) * (size >> m) * array.channels;
  if (uint64_t(bytes) - 8 != expected)
    payload.fail("has the wrong size", std::to_string(2 * expected + 16) + " bytes expected, " +
                                           std::to_string(2 * bytes) + " found");
  array.levels.assign(levels, {});
  std::size_t offset = 16;
  for (uint32_t m = 0; m < levels; ++m) {
    std::vector<uint16_t>& level = array.levels[m];
    level.resize(std::size_t(array.layers) * (size >> m) * (size >> m) * array.channels);
    const uint8_t* data = payload.at(offset, 2 * level.size());
    for (std::size_t i = 0; i < level.size(); ++i)
      level[i] = static_cast<uint16_t>(data[2 * i] | (data[2 * i + 1] << 8));
    offset += 2 * level.size();
  }
}
void encodeDisplacementArray(const Asset& asset, std::vector<uint8_t>& out) {
  encodeTextureArray(asset.displacement->displacement, out);
}
void decodeDisplacementArray(const Payload& payload, Asset& asset) {
  decodeTextureArray(payload, displacementOf(asset).displacement);
}
void encodeNormalArray(const Asset& asset, std::vector<uint8_t>& out) {
  encodeTextureArray(asset.displacement->normals, out);
}
void decodeNormalArray(const Payload& payload, Asset& asset) {
  decodeTextureArray(payload, displacementOf(asset).normals);
}

// A u64 byte length, then the array encoded as in DMAP; length 0 for none.
void appendSizedArray(const AssetTextureArray* array, std::vector<uint8_t>& out) {
  std::vector<uint8_t> bytes;
  if (array) encodeTextureArray(*array, bytes);
  const uint64_t size = bytes.size();
  appendU32(out, static_cast<uint32_t>(size & 0xffffffffu));
  appendU32(out, static_cast<uint32_t>(size >> 32));
  out.insert(out.end(), bytes.begin(), bytes.end());
}
// Reads what appendSizedArray wrote at `offset` (advanced past it); `what` names it in messages.
std::optional<AssetTextureArray> decodeSizedArray(const Payload& payload, std::size_t& offset,
                                                  const std::string& what) {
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
  AssetTextureArray array;
  decodeTextureArray(Payload(part, payload.sourceName()), array);
  offset += std::size_t(size);
  return array;
}

// ---- MTGT: morph targets. u32 count; per target u32 name length and the name's bytes;
// then per target u64 byte length and a texture array encoded as in DMAP. ----
bool hasMorphTargets(const Asset& asset) { return !asset.morphTargets.empty(); }
void encodeMorphTargets(const Asset& asset, std::vector<uint8_t>& out) {
  appendU32(out, static_cast<uint32_t>(asset.morphTargets.size()));
  for (const AssetMorphTarget& target : asset.morphTargets) {
    appendU32(out, static_cast<uint32_t>(target.name.size()));
    out.insert(out.end(), target.name.begin(), target.name.end());
  }
  for (const AssetMorphTarget& target : asset.morphTargets) appendSizedArray(&target.displacement, out);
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
    std::optional<AssetTextureArray> array = decodeSizedArray(payload, offset, "target '" + target.name + "'");
    if (!array) payload.fail("has an empty array", "target '" + target.name + "' has no displacement");
    target.displacement = std::move(*array);
  }
  if (offset != total)
    payload.fail("has trailing bytes", std::to_string(total - offset) + " after the last target");
}

// ---- MWGT: per-texel morph weights, after MTGT. u32 count (= MTGT's); per target a u64 byte
// length (0: the target has none) and a 1-channel texture array encoded as in DMAP. ----
bool hasMorphWeights(const Asset& asset) {
  return std::any_of(asset.morphTargets.begin(), asset.morphTargets.end(),
                     [](const AssetMorphTarget& t) { return t.weights.has_value(); });
}
void encodeMorphWeights(const Asset& asset, std::vector<uint8_t>& out) {
  appendU32(out, static_cast<uint32_t>(asset.morphTargets.size()));
  for (const AssetMorphTarget& target : asset.morphTargets)
    appendSizedArray(target.weights ? &*target.weights : nullptr, out);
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
    target.weights = decodeSizedArray(payload, offset, "the weights of target '" + target.name + "'");
  if (offset != total)
    payload.fail("has trailing bytes", std::to_string(total - offset) + " after the last target");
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
    {chunkTag("DHDR"), "displacement mode and tile size", false, encodeDisplacementHeader,
     decodeDisplacementHeader, hasDisplacement, "displacement"},
    {chunkTag("DTIL"), "displacement tile records", false, encodeTiles, decodeTiles,
     hasDisplacement, "displacement"},
    {chunkTag("DMAP"), "displacement texture array", false, encodeDisplacementArray,
     decodeDisplacementArray, hasDisplacement, "displacement"},
    {chunkTag("NMAP"), "normal texture array", false, encodeNormalArray, decodeNormalArray,
     hasDisplacement, "displacement"},
    {chunkTag("MTGT"), "morph targets", false, encodeMorphTargets, decodeMorphTargets,
     hasMorphTargets, nullptr},
    {chunkTag("MWGT"), "per-texel morph weights", false, encodeMorphWeights, decodeMorphWeights,
     hasMorphWeights, nullptr},
};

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

uint32_t edgeFlagsOf(const std::array<uint32_t, 4>& q) {  // = AccPatch::edgeFlags
  return (q[0] > q[1] ? 1u : 0u) | (q[1] > q[2] ? 2u : 0u) | (q[3] > q[2] ? 4u : 0u) |
         (q[0] > q[3] ? 8u : 0u);
}

std::optional<Problem> textureProblem(const AssetTextureArray& array, const char* name,
                                      uint32_t channels) {
  if (array.channels != channels)
    return Problem{std::string(name) + " has the wrong channel count",
                   std::to_string(array.channels) + ", expected " + std::to_string(channels)};
  const uint32_t size = array.layerSize;
  if (size == 0 || size > kMaxLayerSize || (size & (size - 1)) != 0 || array.layers == 0 ||
      array.layers > kMaxLayers || array.levels.size() != levelCountFor(size))
    return Problem{std::string(name) + " has an invalid layout",
                   std::to_string(array.layers) + " layers " + std::to_string(size) + " wide, " +
                       std::to_string(array.levels.size()) + " levels"};
  for (uint32_t m = 0; m < array.levels.size(); ++m) {
    const std::vector<uint16_t>& level = array.levels[m];
    if (level.size() != std::size_t(array.layers) * (size >> m) * (size >> m) * channels)
      return Problem{std::string(name) + " level " + std::to_string(m) + " has the wrong size",
                     std::to_string(level.size()) + " halves"};
    for (std::size_t i = 0; i < level.size(); ++i) {
      if ((level[i] & 0x7c00u) == 0x7c00u)
        return Problem{std::string(name) + " holds a value that is not finite",
                       "level " + std::to_string(m) + ", half #" + std::to_string(i) + " = " +
                           hex(level[i])};
    }
  }
  return std::nullopt;
}

std::optional<Problem> displacementProblem(const Asset& asset) {
  namespace ds = displacement_sampling;
  const AssetDisplacement& d = *asset.displacement;
  if (d.mode != DisplacementMode::Vector && d.mode != DisplacementMode::Normal)
    return Problem{"displacement mode is unknown",
                   std::to_string(static_cast<uint32_t>(d.mode)) + ", expected 0 or 1"};
  const uint32_t r = d.tileSize;
  if (r == 0 || r > kMaxLayerSize / 2 || (r & (r - 1)) != 0)
    return Problem{"displacement tile size is invalid",
                   std::to_string(r) + ", expected a power of two up to 2048"};
  if (std::optional<Problem> p = textureProblem(
          d.displacement, "displacement array", d.mode == DisplacementMode::Vector ? 3u : 1u))
    return p;
  if (std::optional<Problem> p = textureProblem(d.normals, "normal array", 3u)) return p;
  if (d.normals.layerSize != d.displacement.layerSize || d.normals.layers != d.displacement.layers)
    return Problem{"normal and displacement arrays differ in layout",
                   std::to_string(d.normals.layers) + " x " + std::to_string(d.normals.layerSize) +
                       " against " + std::to_string(d.displacement.layers) + " x " +
                       std::to_string(d.displacement.layerSize)};
  if (d.tiles.size() != asset.base.quads.size())
    return Problem{"displacement tiles do not match the quads",
                   std::to_string(d.tiles.size()) + " tiles for " +
                       std::to_string(asset.base.quads.size()) + " quads"};
  const uint32_t levels = ds::cubistTileLevelCount(r);
  std::vector<std::vector<bool>> used(d.displacement.layers);
  for (std::size_t f = 0; f < d.tiles.size(); ++f) {
    const DisplacementTile& tile = d.tiles[f];
    const std::string name = "displacement tile " + std::to_string(f);
    if (tile.size != r || tile.levels != levels || tile.layerSize != d.displacement.layerSize ||
        tile.layer >= d.displacement.layers)
      return Problem{name + " does not match the arrays",
                     "size " + std::to_string(tile.size) + ", levels " + std::to_string(tile.levels) +
                         ", layer " + std::to_string(tile.layer) + " of a " +
                         std::to_string(tile.layerSize) + " texel layer"};
    if (tile.edgeFlags != edgeFlagsOf(asset.base.quads[f]))
      return Problem{name + " has the wrong edge flags",
                     hex(tile.edgeFlags) + ", the quad's vertex ids give " +
                         hex(edgeFlagsOf(asset.base.quads[f]))};
    for (uint32_t m = 0; m < levels; ++m) {
      const uint32_t columns = ds::cubistTileColumns(tile.layerSize, r, m);
      const uint64_t rows = columns == 0 ? 0 : uint64_t(tile.slot) / columns + 1;
      if (columns == 0 || rows * ds::cubistTilePitch(r, m) > (tile.layerSize >> m))
        return Problem{name + " does not fit its layer",
                       "slot " + std::to_string(tile.slot) + " at level " + std::to_string(m)};
    }
    uint32_t x = 0;
    uint32_t y = 0;
    ds::cubistTileOrigin(tile, 0, x, y);
    if (tile.offsetX != x || tile.offsetY != y)
      return Problem{name + " has an offset that does not match its slot",
                     std::to_string(tile.offsetX) + ", " + std::to_string(tile.offsetY) +
                         " for slot " + std::to_string(tile.slot)};
    std::vector<bool>& slots = used[tile.layer];
    if (slots.size() <= tile.slot) slots.resize(std::size_t(tile.slot) + 1, false);
    if (slots[tile.slot])
      return Problem{name + " shares its slot with another tile",
                     "layer " + std::to_string(tile.layer) + ", slot " + std::to_string(tile.slot)};
    slots[tile.slot] = true;
  }
  return std::nullopt;
}

// Per-texel weights: one channel, the displacement's layout, every value in [0, 1].
std::optional<Problem> morphWeightsProblem(const AssetTextureArray& weights, const std::string& target,
                                           const AssetTextureArray& d) {
  const std::string arrayName = "morph target '" + target + "' weights";
  if (std::optional<Problem> p = textureProblem(weights, arrayName.c_str(), 1u)) return p;
  if (weights.layerSize != d.layerSize || weights.layers != d.layers)
    return Problem{arrayName + " do not match the displacement layout",
                   std::to_string(weights.layers) + " x " + std::to_string(weights.layerSize) + " against " +
                       std::to_string(d.layers) + " x " + std::to_string(d.layerSize)};
  for (std::size_t m = 0; m < weights.levels.size(); ++m)
    for (std::size_t i = 0; i < weights.levels[m].size(); ++i) {
      const uint16_t h = weights.levels[m][i];
      if (h > 0x3c00u && h != 0x8000u)  // above 1.0, or negative (but -0)
        return Problem{arrayName + " hold a value outside [0, 1]",
                       "level " + std::to_string(m) + ", texel #" + std::to_string(i) + " = " + hex(h)};
    }
  return std::nullopt;
}

std::optional<Problem> morphTargetProblem(const Asset& asset) {
  if (asset.morphTargets.size() > kMaxMorphTargets)
    return Problem{"too many morph targets", std::to_string(asset.morphTargets.size()) +
                                                 ", at most " + std::to_string(kMaxMorphTargets)};
  if (!asset.displacement || asset.displacement->mode != DisplacementMode::Vector)
    return Problem{"morph targets need vector displacement",
                   asset.displacement ? "the displacement is along the normal" : "the asset has none"};
  const AssetTextureArray& d = asset.displacement->displacement;
  for (std::size_t t = 0; t < asset.morphTargets.size(); ++t) {
    const AssetMorphTarget& target = asset.morphTargets[t];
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
    const std::string arrayName = "morph target '" + target.name + "' array";
    if (std::optional<Problem> p = textureProblem(target.displacement, arrayName.c_str(), 3u)) return p;
    if (target.displacement.layerSize != d.layerSize || target.displacement.layers != d.layers)
      return Problem{"morph target '" + target.name + "' does not match the displacement layout",
                     std::to_string(target.displacement.layers) + " x " +
                         std::to_string(target.displacement.layerSize) + " against " +
                         std::to_string(d.layers) + " x " + std::to_string(d.layerSize)};
    if (target.weights) {
      if (std::optional<Problem> p = morphWeightsProblem(*target.weights, target.name, d)) return p;
    }
  }
  return std::nullopt;
}

// What must hold in every asset, whoever wrote it.
std::optional<Problem> findInconsistency(const Asset& asset) {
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

std::vector<uint8_t> encodeAsset(const Asset& asset) {
  const std::optional<Problem> problem = findInconsistency(asset);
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
