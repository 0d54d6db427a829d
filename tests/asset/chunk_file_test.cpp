// Files with intact checksums but wrong content, crafted chunk by chunk with ChunkWriter:
// the schema's checks (not the checksums) must refuse them; unknown chunks are skipped.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <string_view>

#include "asset_test_util.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"

namespace cubist {
namespace {

using test::expectWellFormedMessage;
using test::refusal;

struct RawChunk {
  ChunkTag tag;
  std::vector<uint8_t> payload;
};

std::vector<uint8_t> u32s(std::initializer_list<uint32_t> values) {
  std::vector<uint8_t> out;
  for (const uint32_t v : values) appendU32(out, v);
  return out;
}
std::vector<uint8_t> f32s(std::initializer_list<float> values) {
  std::vector<uint8_t> out;
  for (const float v : values) appendF32(out, v);
  return out;
}
std::vector<uint8_t> text(std::string_view s) { return {s.begin(), s.end()}; }

// One quad over four positions: a valid asset to break one chunk of.
std::vector<RawChunk> validChunks() {
  return {{chunkTag("META"), text(R"({"a":1})")},
          {chunkTag("BPOS"), f32s({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0})},
          {chunkTag("BQAD"), u32s({4, 0, 1, 2, 3})},
          {chunkTag("BQSQ"), u32s({4, 7})}};
}

std::vector<uint8_t> build(const std::vector<RawChunk>& chunks,
                           uint32_t version = kAssetFormatVersion) {
  ChunkWriter writer;
  for (const RawChunk& chunk : chunks) writer.add(chunk.tag, chunk.payload);
  return writer.finish(version);
}

std::vector<RawChunk> replaced(ChunkTag tag, std::vector<uint8_t> payload) {
  std::vector<RawChunk> chunks = validChunks();
  for (RawChunk& chunk : chunks) {
    if (chunk.tag == tag) chunk.payload = payload;
  }
  return chunks;
}

void expectRefusedWith(const std::vector<RawChunk>& chunks, const std::string& expected) {
  const std::string message = refusal(build(chunks));
  expectWellFormedMessage(message);
  EXPECT_NE(message.find(expected), std::string::npos) << message;
}

TEST(ChunkFile, ValidCraftedFileDecodes) {
  const Asset asset = decodeAsset(build(validChunks()), "crafted.cubist");
  EXPECT_EQ(asset.base.positions.size(), 4u);
  EXPECT_EQ(asset.base.quads, (std::vector<std::array<uint32_t, 4>>{{0, 1, 2, 3}}));
  EXPECT_EQ(asset.base.quadSquare, std::vector<uint32_t>{7});
  EXPECT_EQ(asset.metadataJson, R"({"a":1})");
}

TEST(ChunkFile, UnknownChunksAreSkippedButStillChecksummed) {
  std::vector<RawChunk> chunks = validChunks();
  chunks.insert(chunks.begin() + 2, RawChunk{chunkTag("ZZZZ"), text("from a newer baker")});
  chunks.push_back({chunkTag("ZZZZ"), {}});  // unknown tags may repeat
  std::vector<uint8_t> bytes = build(chunks);
  EXPECT_EQ(decodeAsset(bytes, "newer.cubist").base.quads.size(), 1u);

  const std::vector<Chunk> parsed = parseChunkFile(bytes, "newer.cubist", kAssetFormatVersion);
  ASSERT_EQ(parsed[2].tag.str(), "ZZZZ");
  bytes[static_cast<std::size_t>(parsed[2].payload.data() - bytes.data())] ^= 0x20;
  expectWellFormedMessage(refusal(bytes));
  EXPECT_NE(refusal(bytes).find("chunk 'ZZZZ' checksum mismatch (chunk #2"), std::string::npos);
}

TEST(ChunkFile, TagsWithOddBytesAreEscapedInMessages) {
  std::vector<RawChunk> chunks = validChunks();
  chunks.push_back({ChunkTag{{'Q', '\n', '\\', '\0'}}, text("x")});
  std::vector<uint8_t> bytes = build(chunks);
  bytes[bytes.size() - 1] ^= 0x01;  // the last chunk's checksum
  EXPECT_NE(refusal(bytes).find(R"(chunk 'Q\x0a\x5c\x00' checksum mismatch)"), std::string::npos)
      << refusal(bytes);
}

TEST(ChunkFile, MissingAndDuplicateChunksAreRefused) {
  std::vector<RawChunk> missing = validChunks();
  missing.erase(missing.begin() + 3);
  expectRefusedWith(missing, "chunk 'BQSQ' is missing (it holds the base quad squares)");

  expectRefusedWith({}, "chunk 'META' is missing");

  std::vector<RawChunk> twice = validChunks();
  twice.push_back(twice[1]);
  expectRefusedWith(twice, "chunk 'BPOS' appears twice (chunks #1 and #4)");
}

TEST(ChunkFile, PartialElementsAreRefused) {
  std::vector<uint8_t> positions = f32s({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  positions.push_back(0);
  expectRefusedWith(replaced(chunkTag("BPOS"), positions),
                    "chunk 'BPOS' size is not a whole number of elements (49 bytes, each 3 x "
                    "float32 position takes 12)");
  expectRefusedWith(replaced(chunkTag("BQAD"), u32s({4, 0, 1, 2})), "chunk 'BQAD' size is not");
  expectRefusedWith(replaced(chunkTag("BQAD"), u32s({3, 0, 1, 2, 3})), "chunk 'BQAD' has an invalid index width");
  expectRefusedWith(replaced(chunkTag("BQAD"), {}), "chunk 'BQAD' has no index width");
  std::vector<uint8_t> squares = u32s({4, 7});
  squares.pop_back();
  expectRefusedWith(replaced(chunkTag("BQSQ"), squares), "chunk 'BQSQ' size is not");
}

TEST(ChunkFile, InconsistentMeshesAreRefused) {
  expectRefusedWith(replaced(chunkTag("BQAD"), u32s({4, 0, 1, 2, 4})),
                    "base mesh quad 0 refers to a missing position (index 4, the mesh has 4 "
                    "positions)");
  expectRefusedWith(replaced(chunkTag("BQAD"), u32s({4, 0, 1, 2, 0xffffffffu})),
                    "refers to a missing position");
  expectRefusedWith(replaced(chunkTag("BQSQ"), u32s({4, 7, 8})),
                    "base quad squares do not match the quads (2 squares for 1 quads)");
  expectRefusedWith(replaced(chunkTag("BQSQ"), u32s({4})), "(0 squares for 1 quads)");

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  expectRefusedWith(replaced(chunkTag("BPOS"), f32s({0, 0, 0, 1, 0, 0, 1, nan, 0, 0, 1, 0})),
                    "base mesh position 2 is not finite (1, nan, 0)");
  expectRefusedWith(replaced(chunkTag("BPOS"), f32s({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, -inf})),
                    "base mesh position 3 is not finite");
}

TEST(ChunkFile, MetadataMustBeAJsonObject) {
  expectRefusedWith(replaced(chunkTag("META"), text("[1, 2]")),
                    "metadata is not a JSON object (it starts with '[')");
  expectRefusedWith(replaced(chunkTag("META"), text(" \"text\"")), "not a JSON object");
  expectRefusedWith(replaced(chunkTag("META"), text("")), "metadata is not valid JSON (");
  expectRefusedWith(replaced(chunkTag("META"), text("{\"a\":}")),
                    "metadata is not valid JSON (parse error at line 1, column 6:");
  expectRefusedWith(replaced(chunkTag("META"), text("{} {}")), "metadata is not valid JSON");
  expectRefusedWith(replaced(chunkTag("META"), text("{\"\xff\":1}")), "not valid JSON");
  std::vector<uint8_t> withNul = text("{}");
  withNul.push_back(0);
  expectRefusedWith(replaced(chunkTag("META"), withNul),
                    "metadata is not valid JSON (NUL byte at offset 2)");
  // Deep nesting is validated without recursion.
  const std::string deep = "{\"a\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  EXPECT_NO_THROW((void)decodeAsset(build(replaced(chunkTag("META"), text(deep))), "deep.cubist"));
  expectRefusedWith(replaced(chunkTag("META"), text(std::string(100000, '['))), "not valid JSON");
}

TEST(ChunkFile, ReservedFieldsMustBeZero) {
  std::vector<uint8_t> bytes = build(validChunks());
  bytes[chunk_layout::kHeaderSize + 4] = 1;  // the first chunk's reserved word
  // Reseal that chunk so that only the reserved check can refuse it.
  const std::size_t checked = chunk_layout::kChunkHeaderSize + 7 + chunk_layout::paddingAfter(7);
  const uint64_t sum = chunkChecksum(std::span(bytes).subspan(chunk_layout::kHeaderSize, checked));
  for (int i = 0; i < 8; ++i) {
    bytes[chunk_layout::kHeaderSize + checked + static_cast<std::size_t>(i)] =
        static_cast<uint8_t>(sum >> (8 * i));
  }
  EXPECT_NE(refusal(bytes).find("chunk 'META' reserved field is not zero"), std::string::npos)
      << refusal(bytes);
}

TEST(ChunkFile, ParserChecksTheVersionItIsGiven) {
  const std::vector<uint8_t> bytes = build(validChunks(), 7);
  EXPECT_EQ(parseChunkFile(bytes, "v7.cubist", 7).size(), 4u);
  EXPECT_THROW(parseChunkFile(bytes, "v7.cubist", 1), InputError);
}

TEST(ChunkFileDeathTest, EncodingAnInconsistentAssetIsABug) {
  Asset asset = test::gridAsset(1);
  asset.base.quads[0][2] = 99;
  EXPECT_DEATH((void)encodeAsset(asset), "internal error.*base mesh quad 0 refers to a missing");
  asset = test::gridAsset(1);
  asset.metadataJson = "null";
  EXPECT_DEATH((void)encodeAsset(asset), "metadata is not a JSON object");
}

}  // namespace
}  // namespace cubist
