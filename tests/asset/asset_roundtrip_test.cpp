// Assets survive encode/decode and write/read unchanged, and the bytes follow the layout.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "asset_test_util.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"

namespace cubist {
namespace {

namespace fs = std::filesystem;
using test::expectSameAsset;
using test::gridAsset;

TEST(AssetRoundTrip, EmptyMesh) {
  const Asset empty;
  const Asset decoded = decodeAsset(encodeAsset(empty), "empty.cubist");
  expectSameAsset(empty, decoded);
  EXPECT_TRUE(decoded.base.positions.empty());
  EXPECT_EQ(decoded.metadataJson, "{}");
}

TEST(AssetRoundTrip, SmallGrid) {
  const Asset asset = gridAsset(3);
  expectSameAsset(asset, decodeAsset(encodeAsset(asset), "grid.cubist"));
}

TEST(AssetRoundTrip, TenThousandQuads) {
  const Asset asset = gridAsset(100);
  ASSERT_EQ(asset.base.quads.size(), 10000u);
  const std::vector<uint8_t> bytes = encodeAsset(asset);
  // 12 bytes per position, 20 per quad (indices and square), plus headers and metadata.
  EXPECT_LT(bytes.size(), 101u * 101u * 12u + 10000u * 20u + 1024u);
  expectSameAsset(asset, decodeAsset(bytes, "big.cubist"));
}

TEST(AssetRoundTrip, PositionsKeepEveryBit) {
  Asset asset;
  asset.base.positions = {{-0.0f, 0.0f, std::numeric_limits<float>::denorm_min()},
                          {std::numeric_limits<float>::max(),
                           std::numeric_limits<float>::lowest(), 1e-30f},
                          {0.1f, -123456.789f, 3.0f}};
  asset.base.quads = {{0, 1, 2, 0}};
  asset.base.quadSquare = {0xffffffffu};
  expectSameAsset(asset, decodeAsset(encodeAsset(asset), "bits.cubist"));
}

TEST(AssetRoundTrip, EncodingIsDeterministic) {
  EXPECT_EQ(encodeAsset(gridAsset(7)), encodeAsset(gridAsset(7)));
}

TEST(AssetLayout, HeaderIsLittleEndianAndPayloadsAligned) {
  const std::vector<uint8_t> bytes = encodeAsset(gridAsset(2));
  ASSERT_GE(bytes.size(), chunk_layout::kHeaderSize);
  EXPECT_TRUE(std::equal(chunk_layout::kMagic.begin(), chunk_layout::kMagic.end(), bytes.begin()));
  EXPECT_EQ(bytes[8], kAssetFormatVersion);
  EXPECT_EQ(bytes[9] | bytes[10] | bytes[11], 0);
  EXPECT_EQ(std::vector<uint8_t>(bytes.begin() + 12, bytes.begin() + 16),
            (std::vector<uint8_t>{0x04, 0x03, 0x02, 0x01}));
  EXPECT_EQ(loadU64(&bytes[24]), bytes.size());
  EXPECT_EQ(bytes.size() % chunk_layout::kAlignment, 0u);

  const std::vector<Chunk> chunks = parseChunkFile(bytes, "layout.cubist", kAssetFormatVersion);
  ASSERT_EQ(chunks.size(), loadU32(&bytes[16]));
  std::vector<std::string> tags;
  for (const Chunk& chunk : chunks) {
    tags.push_back(chunk.tag.str());
    EXPECT_EQ(static_cast<std::size_t>(chunk.payload.data() - bytes.data()) %
                  chunk_layout::kAlignment,
              0u)
        << chunk.tag.str();
  }
  EXPECT_EQ(tags, (std::vector<std::string>{"META", "BPOS", "BQAD", "BQSQ"}));
  // Position 1 of the grid is (1/7, 0, ...): its x is the float's bits, little-endian.
  const uint8_t* x1 = chunks[1].payload.data() + 12;
  EXPECT_EQ(loadU32(x1), std::bit_cast<uint32_t>(1.0f / 7.0f));
  EXPECT_EQ(x1[0], std::bit_cast<uint32_t>(1.0f / 7.0f) & 0xffu);
}

class AssetFileTest : public ::testing::Test {
protected:
  void SetUp() override {
    folder_ = fs::path(CUBIST_TEST_OUTPUT_DIR) / "asset" /
              ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  std::vector<std::string> filesInFolder() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }
  fs::path folder_;
};

TEST_F(AssetFileTest, WriteThenReadAndReplace) {
  const fs::path path = folder_ / "grid.cubist";
  writeAsset(path, gridAsset(4));
  expectSameAsset(gridAsset(4), readAsset(path));
  writeAsset(path, gridAsset(9));  // replaces the old file in one step
  expectSameAsset(gridAsset(9), readAsset(path));
  EXPECT_EQ(filesInFolder(), std::vector<std::string>{"grid.cubist"});  // no temporary left
}

TEST_F(AssetFileTest, WriteIntoMissingFolderNamesThePath) {
  const fs::path path = folder_ / "no-such-folder" / "grid.cubist";
  try {
    writeAsset(path, gridAsset(1));
    FAIL() << "writeAsset succeeded in a missing folder";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(path.string() + ": cannot ", 0), 0u) << message;
    EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
  }
  EXPECT_TRUE(filesInFolder().empty());
}

TEST_F(AssetFileTest, RenameFailureRemovesTheTemporary) {
  // A folder in the way makes the final rename fail after the temporary is written.
  const fs::path path = folder_ / "grid.cubist";
  fs::create_directories(path / "inside");
  EXPECT_THROW(writeAsset(path, gridAsset(1)), InputError);
  EXPECT_EQ(filesInFolder(), std::vector<std::string>{"grid.cubist"});
  EXPECT_TRUE(fs::is_directory(path));
}

TEST_F(AssetFileTest, ReadMissingOrNonRegularFileIsRefused) {
  const fs::path missing = folder_ / "missing.cubist";
  try {
    (void)readAsset(missing);
    FAIL() << "readAsset read a missing file";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              missing.string() + ": cannot open the asset (No such file or directory)");
  }
  try {
    (void)readAsset(folder_);
    FAIL() << "readAsset read a folder";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              folder_.string() + ": cannot read the asset (Is a directory)");
  }
}

TEST_F(AssetFileTest, ReadDamagedFileNamesIt) {
  const fs::path path = folder_ / "damaged.cubist";
  writeAsset(path, gridAsset(2));
  fs::resize_file(path, fs::file_size(path) - 1);
  try {
    (void)readAsset(path);
    FAIL() << "readAsset accepted a truncated file";
  } catch (const InputError& error) {
    test::expectWellFormedMessage(error.what(), path.string());
    EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace cubist
