// cubist-view as a user meets it: errors are one line and exit 1, nothing is written on
// failure, devices can be listed. Every run has validation on and must stay silent.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "runtime_test_support.h"

namespace cubist::test {
namespace {

void expectOneLineError(const ProcessResult& run, const std::string& mustMention) {
  EXPECT_EQ(run.exitCode, 1) << run.err;
  std::vector<std::string> lines = run.errLines();
  ASSERT_EQ(lines.size(), 1u) << run.err;
  EXPECT_EQ(lines[0].rfind("cubist-view: error: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(mustMention), std::string::npos) << lines[0];
}

std::string readBytes(const std::filesystem::path& path) {
  std::ostringstream bytes;
  std::ifstream in(path, std::ios::binary);
  bytes << in.rdbuf();
  return bytes.str();
}

void writeBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST(ViewerCli, DamagedAssetIsOneLineErrorAndWritesNothing) {
  const std::filesystem::path good = writeTestAsset("cli-good.cubist", lShapeAsset());
  const std::string bytes = readBytes(good);
  ASSERT_GT(bytes.size(), 64u);

  // One flipped byte in the middle (a checksum must catch it) and a cut-off file.
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5a);
  const std::string truncated = bytes.substr(0, bytes.size() / 3);
  const std::pair<std::string, std::string> cases[] = {{"cli-flipped.cubist", flipped},
                                                       {"cli-truncated.cubist", truncated}};
  for (const auto& [name, damaged] : cases) {
    const std::filesystem::path path = runtimeOutputDir() / name;
    writeBytes(path, damaged);
    const std::filesystem::path png = runtimeOutputDir() / (name + ".png");
    std::filesystem::remove(png);
    SCOPED_TRACE(name);
    ProcessResult run = runViewer({path.string(), "--headless", "--validate", "-o", png.string()});
    expectOneLineError(run, name);
    EXPECT_FALSE(std::filesystem::exists(png));
    EXPECT_EQ(run.out, "");
  }
}

TEST(ViewerCli, MissingAssetIsOneLineError) {
  const std::filesystem::path missing = runtimeOutputDir() / "no-such-asset.cubist";
  ProcessResult run = runViewer({missing.string(), "--headless", "--validate", "-o", "unused.png"});
  expectOneLineError(run, "no-such-asset.cubist");
}

TEST(ViewerCli, UsageErrorsAreOneLine) {
  const std::filesystem::path asset = writeTestAsset("cli-usage.cubist", lShapeAsset());
  expectOneLineError(runViewer({asset.string(), "--headless", "--validate"}), "-o");
  expectOneLineError(runViewer({asset.string(), "--headless", "-o", "x.png", "--color", "rainbow"}), "rainbow");
  expectOneLineError(runViewer({asset.string(), "--headless", "--validate", "-o", "x.png", "--device", "no-such-gpu"}),
                     "no-such-gpu");
}

TEST(ViewerCli, MorphOptionsAreChecked) {
  const std::filesystem::path asset = writeTestAsset("cli-morph.cubist", lShapeAsset());
  const std::filesystem::path png = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/cli-morph.png";
  std::filesystem::remove(png);
  const auto view = [&](std::vector<std::string> morph) {
    std::vector<std::string> args = {asset.string(), "--headless", "-o", png.string()};
    for (const std::string& m : morph) {
      args.push_back("--morph");
      args.push_back(m);
    }
    return runViewer(args);
  };
  expectOneLineError(view({"smile=0.5"}), "no morph target 'smile'");
  expectOneLineError(view({"smile=0.5"}), asset.string());
  expectOneLineError(view({"a=0.1", "b=0.1", "c=0.1", "d=0.1", "e=0.1"}), "at most 4 morph targets");
  expectOneLineError(view({"smile"}), "NAME=WEIGHT");
  expectOneLineError(view({"smile=half"}), "NAME=WEIGHT");
  expectOneLineError(view({"=0.5"}), "NAME=WEIGHT");
  expectOneLineError(view({"a=0.5", "a=0.2"}), "given twice");
  EXPECT_FALSE(std::filesystem::exists(png));
}

TEST(ViewerCli, TessellationOptionsAreChecked) {
  const std::filesystem::path asset = writeTestAsset("cli-tess.cubist", lShapeAsset());
  expectOneLineError(runViewer({asset.string(), "--headless", "-o", "x.png", "--tess", "0"}), "--tess");
  expectOneLineError(runViewer({asset.string(), "--headless", "-o", "x.png", "--tess", "65"}), "--tess");
  expectOneLineError(runViewer({asset.string(), "--headless", "-o", "x.png", "--spacing", "even"}), "even");
  expectOneLineError(runViewer({asset.string(), "--headless", "-o", "x.png", "--color", "valence"}), "valence");
  expectOneLineError(runViewer({asset.string(), "--headless", "-o", "x.png", "--vertex-budget", "10"}),
                     "--vertex-budget");
  expectOneLineError(runViewer({asset.string(), "--bench", "--headless", "-o", "x.png"}), "--bench");
}

TEST(ViewerCli, EveryColourModeRenders) {
  const std::filesystem::path asset = writeTestAsset("cli-colours.cubist", lShapeAsset());
  for (const char* color : {"shaded", "patches", "irregular", "normals"}) {
    for (bool base : {false, true}) {
      const std::filesystem::path png = runtimeOutputDir() / (std::string("cli-") + color + (base ? "-base" : "") + ".png");
      std::vector<std::string> args = {asset.string(), "--headless", "--validate", "-o", png.string(), "--color", color,
                                       "--width", "96", "--height", "96"};
      if (base) args.push_back("--base");
      ProcessResult run = runViewer(args);
      EXPECT_EQ(run.exitCode, 0) << color << (base ? " --base: " : ": ") << run.err;
      EXPECT_EQ(run.err, "");
      EXPECT_TRUE(std::filesystem::exists(png)) << png;
    }
  }
}

// --bench prints its Markdown table: a header, a separator and one row per level, with the
// three variants' frame rates.
TEST(ViewerCli, BenchPrintsAMarkdownTable) {
  const std::filesystem::path asset = writeTestAsset("cli-bench.cubist", lShapeAsset());
  ProcessResult run = runViewer({asset.string(), "--bench", "--validate", "--bench-levels", "2,5", "--bench-frames",
                                 "2", "--width", "160", "--height", "90"});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "");
  std::istringstream lines(run.out);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("|", 0) == 0) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u) << run.out;
  EXPECT_NE(rows[0].find("ACC fps"), std::string::npos);
  EXPECT_NE(rows[0].find("bilinear fps"), std::string::npos);
  EXPECT_NE(rows[0].find("mesh fps"), std::string::npos);
  EXPECT_EQ(rows[2].rfind("| 2 | 704 |", 0), 0u) << rows[2];  // 88 faces x 2 x 2^2 triangles
  EXPECT_EQ(rows[3].rfind("| 5 | 4400 |", 0), 0u) << rows[3];
}

TEST(ViewerCli, ListsDevicesAndMarksTheDefault) {
  ProcessResult run = runViewer({"--list-devices", "--validate"});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "");
  // This machine has no GPU, so lavapipe (a CPU device) must be listed and chosen.
  EXPECT_NE(run.out.find("* "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("llvmpipe"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("CPU"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace cubist::test
