// cubist-view as a user meets it: errors are one line and exit 1, nothing is written on
// failure, devices can be listed. Every run has validation on and must stay silent.
#include <cstring>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cubist/engine/acc_patches.h"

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
  // The window's screenshot is of the last of a fixed number of frames, and only of a window.
  expectOneLineError(runViewer({asset.string(), "--screenshot", "x.png"}), "--frames");
  expectOneLineError(runViewer({asset.string(), "--headless", "-o", "x.png", "--frames", "2", "--screenshot", "y.png"}),
                     "--screenshot");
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

// The heat colourings need the bake's heat maps: an asset without them (lShapeAsset has no
// displacement, like any asset baked before them) gets one line saying to bake it again, and
// they colour the ACC surface only.
TEST(ViewerCli, HeatColouringsNeedHeatMaps) {
  const std::filesystem::path asset = writeTestAsset("cli-heat.cubist", lShapeAsset());
  const std::filesystem::path png = runtimeOutputDir() / "cli-heat.png";
  std::filesystem::remove(png);
  for (const char* color : {"angle", "area", "distance"}) {
    SCOPED_TRACE(color);
    const ProcessResult run = runViewer({asset.string(), "--headless", "--validate", "-o", png.string(), "--color", color});
    expectOneLineError(run, "no heat maps");
    expectOneLineError(run, asset.string());
    expectOneLineError(runViewer({asset.string(), "--headless", "-o", png.string(), "--color", color, "--base"}),
                       "drop --base");
  }
  EXPECT_FALSE(std::filesystem::exists(png));
}

// The paint colouring needs paint (cubist-paint writes it) and the ACC surface.
TEST(ViewerCli, PaintColouringNeedsPaint) {
  const std::filesystem::path asset = writeTestAsset("cli-paint.cubist", lShapeAsset());
  const std::filesystem::path png = runtimeOutputDir() / "cli-paint.png";
  std::filesystem::remove(png);
  const ProcessResult run = runViewer({asset.string(), "--headless", "--validate", "-o", png.string(), "--color", "paint"});
  expectOneLineError(run, "has no paint");
  expectOneLineError(runViewer({asset.string(), "--headless", "-o", png.string(), "--color", "paint", "--base"}),
                     "drop --base");
  EXPECT_FALSE(std::filesystem::exists(png));
}

// --bench prints its Markdown table: a header, a separator and one row per level, with the
// three variants' frame rates, the patches drawn and culled (culling off: none) and the
// triangles the device counted, the same for every variant.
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
  EXPECT_NE(rows[0].find("ACC patches drawn / culled"), std::string::npos);
  EXPECT_NE(rows[0].find("device triangles: ACC / bilinear / mesh"), std::string::npos);
  EXPECT_EQ(rows[2].rfind("| 2 | 704 |", 0), 0u) << rows[2];  // 88 faces x 2 x 2^2 triangles
  EXPECT_EQ(rows[3].rfind("| 5 | 4400 |", 0), 0u) << rows[3];
  // lavapipe has pipeline statistics queries; with equal spacing every variant draws the same
  // 2 N^2 triangles a face (cubistInnerLevel raises a framed inner level only to 2 there).
  EXPECT_NE(rows[2].find("| 88 / 0 | 704 / 704 / 704 |"), std::string::npos) << rows[2];
  EXPECT_NE(rows[3].find("| 88 / 0 | 4400 / 4400 / 4400 |"), std::string::npos) << rows[3];
}

// A reference for --bench-scene as cubist-mesh-reference --write-levels lays it out, made
// here from the asset itself: the input is the ACC surface sampled on an n x n grid per face
// (so the whole mesh and Cubist draw the same surface), levels at n and n / 4 per face with
// stated distances.
void writeGridPly(const std::filesystem::path& path, const cubist::AccPatches& acc, uint32_t n) {
  std::string vertices, faces;
  uint32_t vertexCount = 0, faceCount = 0;
  const auto u32 = [](std::string& out, uint32_t v) {
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
  };
  for (uint32_t face = 0; face < acc.patches.size(); ++face) {
    const uint32_t first = vertexCount;
    for (uint32_t j = 0; j <= n; ++j)
      for (uint32_t i = 0; i <= n; ++i) {
        const glm::vec3 p = cubist::evaluate(acc, face, float(i) / float(n), float(j) / float(n)).position;
        for (int k = 0; k < 3; ++k) {
          uint32_t bits = 0;
          std::memcpy(&bits, &p[k], sizeof(bits));
          u32(vertices, bits);
        }
        ++vertexCount;
      }
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t a = first + j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
        for (const std::array<uint32_t, 3> t : {std::array<uint32_t, 3>{a, b, c}, {a, c, d}}) {
          faces.push_back(3);
          for (uint32_t v : t) u32(faces, v);
          ++faceCount;
        }
      }
  }
  writeBytes(path, "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertexCount) +
                       "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                       std::to_string(faceCount) + "\nproperty list uchar uint vertex_indices\nend_header\n" +
                       vertices + faces);
}

std::filesystem::path writeSceneReference(const std::string& name, const Asset& asset, const std::string& hash) {
  const std::filesystem::path dir = runtimeOutputDir() / name;
  std::filesystem::create_directories(dir);
  QuadMesh quads;
  for (const glm::vec3& p : asset.base.positions) quads.positions.emplace_back(p);
  quads.quads = asset.base.quads;
  const AccPatches acc = buildAccPatches(quads);
  const uint32_t faces = static_cast<uint32_t>(acc.patches.size());
  writeGridPly(dir / "input.ply", acc, 16);
  writeGridPly(dir / "level-0.ply", acc, 16);
  writeGridPly(dir / "level-1.ply", acc, 4);
  const nlohmann::json levels = {
      {"format", "cubist-mesh-levels"},
      {"version", 1},
      {"mesh_content_hash", hash},
      {"diagonal", 1.0},
      {"input", {{"file", "input.ply"}, {"triangles", 512 * faces}}},
      {"levels",
       {{{"file", "level-0.ply"}, {"ratio", 1.0}, {"triangles", 512 * faces}, {"hausdorff", 0.0},
         {"hausdorff_relative", 0.0}},
        {{"file", "level-1.ply"}, {"ratio", 1.0 / 16}, {"triangles", 32 * faces}, {"hausdorff", 0.05},
         {"hausdorff_relative", 0.05}}}}};
  writeBytes(dir / "levels.json", levels.dump());
  return dir;
}

// --bench-scene prints a row per distance; the triangles come from the pipeline statistics
// (the whole mesh's are exactly its own), and with the mesh sampled from the ACC surface itself
// and Cubist tessellated finely (2 px per segment) their frames agree where the object is large
// enough for a pixel's shift at the silhouette not to dominate: the camera, the coordinates and
// the shading of the two draws match. Frame rates are printed, not judged.
TEST(ViewerCli, BenchScenePrintsARowPerDistance) {
  Asset asset = lShapeAsset();
  asset.metadataJson = R"({"inputs": {"mesh": "xxh3:00000000000000aa"}})";
  const std::filesystem::path path = writeTestAsset("cli-bench-scene.cubist", asset);
  const std::filesystem::path reference =
      writeSceneReference("cli-bench-scene-reference", asset, "xxh3:00000000000000aa");
  ProcessResult run = runViewer({path.string(), "--bench-scene", "--reference", reference.string(), "--validate",
                                 "--bench-frames", "1", "--pixels-per-edge", "2", "--width", "640", "--height", "360"});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "");
  std::istringstream lines(run.out);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream cellStream(line.substr(2));
    for (std::string cell; std::getline(cellStream, cell, '|');)
      if (const std::size_t first = cell.find_first_not_of(' '); first != std::string::npos)
        cells.push_back(cell.substr(first, cell.find_last_not_of(' ') + 1 - first));
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 4u) << run.out;  // the header and three distances
  EXPECT_EQ(rows[0][8], "mesh triangles");
  EXPECT_EQ(rows[0][13], "Cubist vs mesh");
  const char* shares[] = {"100%", "30%", "10%"};
  for (std::size_t r = 1; r < 4; ++r) {
    SCOPED_TRACE(run.out);
    ASSERT_EQ(rows[r].size(), rows[0].size());
    EXPECT_EQ(rows[r][0], shares[r - 1]);
    EXPECT_EQ(rows[r][8], std::to_string(88 * 512));
    double mad = 0.0, over = 0.0;
    ASSERT_EQ(std::sscanf(rows[r][13].c_str(), "%lf / %lf%%", &mad, &over), 2) << rows[r][13];
    if (r < 3) {  // 100% and 30%; at 10% the L is 36 pixels tall
      EXPECT_LT(mad, 2.0);
      EXPECT_LT(over, 4.0);
    }
  }
  // Close up the full grid is the level within a pixel; far away the coarse one is.
  EXPECT_EQ(rows[1][10], "1, 0.00");
  EXPECT_EQ(rows[3][10].rfind("1/16, ", 0), 0u) << rows[3][10];
}

TEST(ViewerCli, BenchSceneRefusesAReferenceOfAnotherMesh) {
  Asset asset = lShapeAsset();
  const std::filesystem::path noHash = writeTestAsset("cli-bench-scene-nohash.cubist", asset);
  asset.metadataJson = R"({"inputs": {"mesh": "xxh3:00000000000000bb"}})";
  const std::filesystem::path path = writeTestAsset("cli-bench-scene-other.cubist", asset);
  const std::filesystem::path reference = writeSceneReference("cli-bench-scene-other", asset, "xxh3:00000000000000cc");
  expectOneLineError(runViewer({path.string(), "--bench-scene"}), "--reference");
  expectOneLineError(runViewer({path.string(), "--bench-scene", "--reference", reference.string()}),
                     "was written from a mesh of content hash xxh3:00000000000000cc");
  expectOneLineError(runViewer({noHash.string(), "--bench-scene", "--reference", reference.string()}),
                     "records no input mesh hash");
  expectOneLineError(runViewer({path.string(), "--bench-scene", "--reference", (reference / "none").string()}),
                     "levels.json: cannot be opened");
  expectOneLineError(runViewer({path.string(), "--bench-scene", "--reference", reference.string(), "--tess", "4"}),
                     "--tess");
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
