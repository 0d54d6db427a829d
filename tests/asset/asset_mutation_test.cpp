// Damaged files: every truncation, bit flip and absurd size is refused with an InputError,
// never accepted and never a crash (this test also runs under AddressSanitizer + UBSan).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>

#include "asset_test_util.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"

namespace cubist {
namespace {

using test::expectWellFormedMessage;
using test::gridAsset;
using test::refusal;
using test::storeU32;

constexpr uint64_t kMax64 = std::numeric_limits<uint64_t>::max();

void storeU64(std::vector<uint8_t>& bytes, std::size_t offset, uint64_t value) {
  for (int i = 0; i < 8; ++i) bytes[offset + i] = static_cast<uint8_t>(value >> (8 * i));
}
// After a deliberate header change, so that the check behind the checksum is what refuses.
void resealHeader(std::vector<uint8_t>& bytes) {
  storeU64(bytes, chunk_layout::kHeaderChecksumOffset,
           chunkChecksum(std::span(bytes).first(chunk_layout::kHeaderChecksumOffset)));
}

// Offsets where a reader's view of the file changes: header fields, and each chunk's tag,
// size, payload, padding and checksum.
std::set<std::size_t> boundaries(const std::vector<uint8_t>& bytes) {
  std::set<std::size_t> at = {0, 8, 12, 16, 20, 24, 32, 40, chunk_layout::kHeaderSize};
  for (const Chunk& chunk : parseChunkFile(bytes, "sample.cubist", kAssetFormatVersion)) {
    const std::size_t payload = static_cast<std::size_t>(chunk.payload.data() - bytes.data());
    const std::size_t checksum =
        payload + chunk.payload.size() + chunk_layout::paddingAfter(chunk.payload.size());
    for (const std::size_t offset : {chunk.offset, chunk.offset + 4, chunk.offset + 8, payload,
                                     payload + chunk.payload.size(), checksum, checksum + 8}) {
      for (const std::size_t near : {offset - 1, offset, offset + 1}) {
        if (near < bytes.size()) at.insert(near);
      }
    }
  }
  return at;
}

class AssetMutation : public ::testing::Test {
protected:
  const Asset small_ = gridAsset(3);
  const std::vector<uint8_t> smallBytes_ = encodeAsset(small_);
  const std::vector<uint8_t> bigBytes_ = encodeAsset(gridAsset(100));
};

TEST_F(AssetMutation, EveryTruncationOfASmallAssetIsRefused) {
  for (std::size_t length = 0; length < smallBytes_.size(); ++length) {
    SCOPED_TRACE(length);
    const std::string message = refusal(std::span(smallBytes_).first(length));
    expectWellFormedMessage(message);
    EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  }
}

TEST_F(AssetMutation, TruncationAtBoundariesAndSpreadOffsetsOfALargeAssetIsRefused) {
  std::set<std::size_t> lengths = boundaries(bigBytes_);
  for (std::size_t length = 0; length < bigBytes_.size(); length += 997) lengths.insert(length);
  for (const std::size_t length : lengths) {
    SCOPED_TRACE(length);
    expectWellFormedMessage(refusal(std::span(bigBytes_).first(length)));
  }
}

// Checksums cover every byte of the file, so no flipped bit can go unnoticed.
TEST_F(AssetMutation, EveryBitFlipOfASmallAssetIsRefused) {
  std::vector<uint8_t> bytes = smallBytes_;
  for (std::size_t bit = 0; bit < 8 * bytes.size(); ++bit) {
    SCOPED_TRACE(bit);
    bytes[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    expectWellFormedMessage(refusal(bytes));
    bytes[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
  test::expectSameAsset(small_, decodeAsset(bytes, "sample.cubist"));  // restored intact
}

TEST_F(AssetMutation, HeaderAndSpreadBitFlipsOfALargeAssetAreRefused) {
  std::vector<std::size_t> bits;
  for (std::size_t bit = 0; bit < 8 * chunk_layout::kHeaderSize; ++bit) bits.push_back(bit);
  std::mt19937_64 random(20240611);
  std::uniform_int_distribution<std::size_t> anyBit(0, 8 * bigBytes_.size() - 1);
  for (int i = 0; i < 3000; ++i) bits.push_back(anyBit(random));
  for (const std::size_t offset : boundaries(bigBytes_)) bits.push_back(8 * offset + offset % 8);

  std::vector<uint8_t> bytes = bigBytes_;
  for (const std::size_t bit : bits) {
    SCOPED_TRACE(bit);
    bytes[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    refusal(bytes);
    bytes[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
}

TEST_F(AssetMutation, HugeChunkSizesAreRefused) {
  const std::vector<Chunk> chunks =
      parseChunkFile(smallBytes_, "sample.cubist", kAssetFormatVersion);
  for (const Chunk& chunk : chunks) {
    const uint64_t size = chunk.payload.size();
    for (const uint64_t huge : {uint64_t{1} << 32, uint64_t{1} << 63, kMax64, kMax64 - 7,
                                size + 1, size + 16, size - 1, uint64_t{0}}) {
      if (huge == size) continue;
      SCOPED_TRACE(chunk.tag.str() + " size " + std::to_string(huge));
      std::vector<uint8_t> bytes = smallBytes_;
      storeU64(bytes, chunk.offset + 8, huge);
      const std::string message = refusal(bytes);
      expectWellFormedMessage(message);
      EXPECT_NE(message.find("chunk '" + chunk.tag.str() + "'"), std::string::npos) << message;
    }
  }
  std::vector<uint8_t> bytes = smallBytes_;
  storeU64(bytes, chunks[1].offset + 8, uint64_t{1} << 63);
  EXPECT_NE(refusal(bytes).find("chunk 'BPOS' size is impossible (chunk #1 at offset 0x"),
            std::string::npos)
      << refusal(bytes);
}

// The header fields are resealed, so that the size checks themselves are what refuses.
TEST_F(AssetMutation, HugeHeaderSizesAndCountsAreRefused) {
  const uint64_t size = smallBytes_.size();
  for (const uint64_t huge : {uint64_t{1} << 32, uint64_t{1} << 63, kMax64, size + 1, size - 1,
                              uint64_t{0}}) {
    SCOPED_TRACE(huge);
    std::vector<uint8_t> bytes = smallBytes_;
    storeU64(bytes, 24, huge);
    resealHeader(bytes);
    expectWellFormedMessage(refusal(bytes));
  }
  for (const uint32_t count : {0u, 3u, 5u, 1000u, 0x7fffffffu, 0xffffffffu}) {
    SCOPED_TRACE(count);
    std::vector<uint8_t> bytes = smallBytes_;
    storeU32(bytes, 16, count);
    resealHeader(bytes);
    expectWellFormedMessage(refusal(bytes));
  }
  std::vector<uint8_t> bytes = smallBytes_;
  storeU32(bytes, 16, 0xffffffffu);
  resealHeader(bytes);
  EXPECT_NE(refusal(bytes).find("header chunk count is impossible (4294967295 chunks cannot fit"),
            std::string::npos);
}

TEST_F(AssetMutation, WrongMagicIsNotAnAsset) {
  for (const char* start : {"CUBIST\1\0", "cubist\0\0", "\x89PNG\r\n\x1a\n", "{\"json\":"}) {
    std::vector<uint8_t> bytes = smallBytes_;
    std::copy_n(start, 8, bytes.begin());
    const std::string message = refusal(bytes, "mesh.obj");
    EXPECT_EQ(message.rfind("mesh.obj: is not a .cubist asset (", 0), 0u) << message;
  }
}

TEST_F(AssetMutation, OtherVersionsNameBothVersions) {
  for (const uint32_t version : {0u, 1u, 3u, 0x01000000u}) {
    std::vector<uint8_t> bytes = smallBytes_;
    storeU32(bytes, 8, version);
    resealHeader(bytes);
    EXPECT_EQ(refusal(bytes),
              "sample.cubist: format version " + std::to_string(version) +
                  " is not supported (this build reads version 2 only); re-bake the asset with "
                  "this build's cubist-bake");
  }
}

TEST_F(AssetMutation, BigEndianFileIsRefused) {
  std::vector<uint8_t> bytes = smallBytes_;
  storeU32(bytes, 12, 0x04030201u);
  EXPECT_NE(refusal(bytes).find("byte-order mark is wrong (read 0x4030201, expected 0x1020304)"),
            std::string::npos);
}

TEST_F(AssetMutation, TrailingGarbageIsRefused) {
  for (const std::size_t extra : {std::size_t{1}, std::size_t{16}, smallBytes_.size()}) {
    std::vector<uint8_t> bytes = smallBytes_;
    bytes.insert(bytes.end(), smallBytes_.begin(),
                 smallBytes_.begin() + static_cast<std::ptrdiff_t>(extra));
    const std::string message = refusal(bytes);
    expectWellFormedMessage(message);
    EXPECT_NE(message.find("trailing data"), std::string::npos) << message;
  }
}

TEST_F(AssetMutation, ChecksumMismatchSaysWhichChunk) {
  std::vector<uint8_t> bytes = smallBytes_;
  const std::vector<Chunk> chunks = parseChunkFile(bytes, "sample.cubist", kAssetFormatVersion);
  const std::size_t inPositions = static_cast<std::size_t>(chunks[1].payload.data() - bytes.data());
  bytes[inPositions + 5] ^= 0x10;
  const std::string message = refusal(bytes);
  EXPECT_EQ(message.rfind("sample.cubist: chunk 'BPOS' checksum mismatch (chunk #1 at offset 0x", 0),
            0u)
      << message;
  EXPECT_NE(message.find(": stored 0x"), std::string::npos) << message;
  EXPECT_NE(message.find("); the file is damaged, re-bake the asset"), std::string::npos)
      << message;

  bytes = smallBytes_;
  bytes[20] ^= 0x01;  // a reserved header byte: still covered by the header checksum
  EXPECT_EQ(refusal(bytes).rfind("sample.cubist: header checksum mismatch (stored 0x", 0), 0u);
}

}  // namespace
}  // namespace cubist
