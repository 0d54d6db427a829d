// Hermetic bakes (docs/asset-build.md): an asset's bytes depend only on its inputs' contents,
// the options and the Cubist version, never on paths, folders or the thread count; the
// report and the asset record those three so that a build cache can key on them; and a bake
// reads only the files it is given and writes only the files it declares, each atomically.
#include <gtest/gtest.h>
#include <xxhash.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cubist/engine/asset.h"
#include "run_process.h"

namespace fs = std::filesystem;
using cubist::test::runProcess;
using nlohmann::json;

namespace {

const fs::path kContent = CUBIST_CONTENT_DIR;
const fs::path kMesh = kContent / "meshes" / "bunny-small.off";
const fs::path kPolycube = kContent / "bunny-small.polycube.json";
const fs::path kStrokes = kContent / "bunny-small.strokes.json";
// Coarse enough for a bake of about a second: what is checked here holds at any level.
const std::vector<std::string> kQuick = {"--levels", "2"};

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string xxh3(const std::string& bytes) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx",
                static_cast<unsigned long long>(XXH3_64bits(bytes.data(), bytes.size())));
  return std::string("xxh3:") + text;
}

class HermeticBake : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(CUBIST_TEST_OUTPUT_DIR) / "hermetic" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  static std::vector<std::string> inputs(const fs::path& mesh, const fs::path& polycube, const fs::path& strokes) {
    return {"--mesh", mesh.string(), "--polycube", polycube.string(), "--strokes", strokes.string()};
  }

  // cubist-bake with these arguments; expects success.
  static std::string run(std::vector<std::string> args) {
    args.insert(args.begin(), CUBIST_BAKE_EXE);
    const auto result = runProcess(args);
    EXPECT_EQ(result.exitCode, 0) << result.output;
    return result.output;
  }

  static json cacheKey(std::vector<std::string> args) {
    args.push_back("--cache-key");
    return json::parse(run(args));
  }

  fs::path dir_;
};

TEST_F(HermeticBake, SameBytesWithAnyThreadCount) {
  std::vector<std::string> args = inputs(kMesh, kPolycube, kStrokes);
  args.insert(args.end(), kQuick.begin(), kQuick.end());
  for (const char* threads : {"1", "3"}) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--threads", threads, "-o", (dir_ / (std::string("t") + threads + ".cubist")).string()});
    run(a);
  }
  const std::string one = readBytes(dir_ / "t1.cubist");
  ASSERT_FALSE(one.empty());
  EXPECT_TRUE(one == readBytes(dir_ / "t3.cubist")) << "the asset changed with the thread count";
}

// The same contents under other names, in another folder, written to another name: the same
// asset and the same cache key; only the report's paths differ.
TEST_F(HermeticBake, SameBytesFromOtherPathsAndNames) {
  const fs::path elsewhere = dir_ / "elsewhere" / "deeper";
  fs::create_directories(elsewhere);
  fs::copy_file(kMesh, elsewhere / "model.off");
  fs::copy_file(kPolycube, elsewhere / "cells.json");
  fs::copy_file(kStrokes, elsewhere / "marks.json");
  std::vector<std::string> first = inputs(kMesh, kPolycube, kStrokes);
  first.insert(first.end(), kQuick.begin(), kQuick.end());
  std::vector<std::string> second = inputs(elsewhere / "model.off", elsewhere / "cells.json", elsewhere / "marks.json");
  second.insert(second.end(), kQuick.begin(), kQuick.end());
  std::vector<std::string> a = first, b = second;
  a.insert(a.end(), {"-o", (dir_ / "a.cubist").string(), "--report", (dir_ / "a.json").string()});
  b.insert(b.end(), {"-o", (elsewhere / "other-name.cubist").string(), "--report", (elsewhere / "r.json").string()});
  run(a);
  run(b);
  EXPECT_TRUE(readBytes(dir_ / "a.cubist") == readBytes(elsewhere / "other-name.cubist"))
      << "the asset depends on a path";
  const json ra = json::parse(readBytes(dir_ / "a.json")), rb = json::parse(readBytes(elsewhere / "r.json"));
  EXPECT_EQ(ra["cache"]["key"], rb["cache"]["key"]);
  EXPECT_EQ(ra["cache"]["options_hash"], rb["cache"]["options_hash"]);
  EXPECT_NE(ra["cache"]["inputs"][0]["path"], rb["cache"]["inputs"][0]["path"]);
}

// report.json's "cache": the version CMake's project() gives, each input's hash of its bytes,
// the options and their hash; the same record as --cache-key gives before any bake. The
// asset's metadata holds the version.
TEST_F(HermeticBake, ReportAndAssetRecordWhatTheBytesDependOn) {
  std::vector<std::string> args = inputs(kMesh, kPolycube, kStrokes);
  args.insert(args.end(), kQuick.begin(), kQuick.end());
  const json before = cacheKey(args);
  args.insert(args.end(), {"-o", (dir_ / "a.cubist").string(), "--report", (dir_ / "a.json").string()});
  run(args);
  const json cache = json::parse(readBytes(dir_ / "a.json"))["cache"];
  EXPECT_EQ(cache, before);
  EXPECT_EQ(cache["cubist_version"], CUBIST_PROJECT_VERSION);
  ASSERT_EQ(cache["inputs"].size(), 3u);
  const std::map<std::string, fs::path> files = {{"mesh", kMesh}, {"polycube", kPolycube}, {"strokes", kStrokes}};
  for (const json& input : cache["inputs"]) {
    const std::string role = input["role"];
    ASSERT_TRUE(files.count(role)) << role;
    EXPECT_EQ(input["path"], files.at(role).string());
    EXPECT_EQ(input["content_hash"], xxh3(readBytes(files.at(role)))) << role;
  }
  EXPECT_EQ(cache["options"]["levels"], 2);
  EXPECT_EQ(cache["options_hash"], xxh3(cache["options"].dump()));
  const json metadata = json::parse(cubist::readAsset(dir_ / "a.cubist").metadataJson);
  EXPECT_EQ(metadata["cubist_version"], CUBIST_PROJECT_VERSION);
}

// The options hash follows what changes the bytes and nothing else.
TEST_F(HermeticBake, OptionsHashFollowsOnlyWhatChangesTheAsset) {
  const std::vector<std::string> base = inputs(kMesh, kPolycube, kStrokes);
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return cacheKey(args);
  };
  const json plain = with({});
  // Defaults written out, flags in another order, threads, outputs and extra files for people.
  for (const std::vector<std::string>& same :
       {std::vector<std::string>{"--levels", "5", "--max-error", "0.002"},
        {"--displacement", "vector", "--threads", "2"},
        {"-o", (dir_ / "x.cubist").string(), "--report", (dir_ / "x.json").string()},
        {"--export-base", (dir_ / "base.obj").string(), "--debug-dir", dir_.string()}}) {
    const json k = with(same);
    EXPECT_EQ(k["options_hash"], plain["options_hash"]) << same.front();
    EXPECT_EQ(k["key"], plain["key"]) << same.front();
  }
  for (const std::vector<std::string>& other :
       {std::vector<std::string>{"--levels", "4"}, {"--max-error", "0.003"}, {"--tile", "16"},
        {"--displacement", "normal"}, {"--fill-holes"}, {"--repair"}, {"--no-relax"}, {"--no-heat-maps"}}) {
    const json k = with(other);
    EXPECT_NE(k["options_hash"], plain["options_hash"]) << other.front();
    EXPECT_NE(k["key"], plain["key"]) << other.front();
  }
  // An edited input changes its hash and the key, not the options' hash.
  const fs::path edited = dir_ / "edited.strokes.json";
  std::ofstream(edited, std::ios::binary) << readBytes(kStrokes) << "\n";
  const json k = cacheKey(inputs(kMesh, kPolycube, edited));
  EXPECT_EQ(k["options_hash"], plain["options_hash"]);
  EXPECT_NE(k["key"], plain["key"]);
  EXPECT_NE(k["inputs"][2]["content_hash"], plain["inputs"][2]["content_hash"]);
}

TEST_F(HermeticBake, CacheKeyOfAMissingInputIsAnError) {
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (dir_ / "nope.off").string(), "--cache-key"});
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.output.find("nope.off"), std::string::npos) << result.output;
}

// Under strace: every file the bake opens outside the system's folders is a declared input
// (read only), an output's folder (to sync the rename), or a declared output's temporary file,
// created beside it and renamed onto it. Run for a bake with a polycube and strokes and for
// one that makes its own (which also writes NAME.polycube.json and NAME.strokes.json).
struct TracedBake {
  std::set<std::string> read, written, renamedOnto, folders, other;
};

bool systemPath(const std::string& path) {
  for (const char* prefix : {"/usr/", "/lib", "/etc/", "/proc/", "/sys/", "/dev/"})
    if (path.rfind(prefix, 0) == 0) return true;
  return false;
}

TracedBake traceBake(const fs::path& dir, std::vector<std::string> args) {
  const fs::path log = dir / "strace.log";
  std::vector<std::string> command = {STRACE_EXE, "-f", "-qq", "-o", log.string(), "-e",
                                      "trace=open,openat,openat2,creat,rename,renameat,renameat2,link,linkat,"
                                      "symlink,symlinkat,truncate,unlink,unlinkat,mkdir,mkdirat",
                                      CUBIST_BAKE_EXE};
  command.insert(command.end(), args.begin(), args.end());
  // One thread: strace stops every thread at each traced call, and OpenMP's threads waiting on
  // one another under it made the bake several times slower on loaded cores. Which files are
  // opened does not depend on the threads.
  command.insert(command.end(), {"--threads", "1"});
  const auto result = runProcess(command);
  EXPECT_EQ(result.exitCode, 0) << result.output;
  TracedBake traced;
  std::ifstream in(log);
  const std::regex open(R"re(open(?:at2?)?\((?:AT_FDCWD, )?"([^"]+)", ([A-Z_|]+).*= (-?\d+))re");
  const std::regex rename(R"re(rename(?:at2?)?\((?:AT_FDCWD, )?"([^"]+)", (?:AT_FDCWD, )?"([^"]+)".*= 0)re");
  const std::regex anyPath(R"re(\w+\((?:AT_FDCWD, )?"([^"]+)")re");
  std::smatch m;
  for (std::string line; std::getline(in, line);) {
    if (std::regex_search(line, m, open)) {
      const std::string path = m[1], flags = m[2];
      if (systemPath(path) || std::stoi(m[3]) < 0) continue;
      if (flags.find("O_DIRECTORY") != std::string::npos) traced.folders.insert(path);
      else if (flags.find("O_WRONLY") != std::string::npos || flags.find("O_RDWR") != std::string::npos)
        traced.written.insert(path);
      else traced.read.insert(path);
    } else if (std::regex_search(line, m, rename)) {
      traced.renamedOnto.insert(std::string(m[2]) + " <- " + std::string(m[1]));
    } else if (std::regex_search(line, m, anyPath) && !systemPath(m[1])) {
      traced.other.insert(line);
    }
  }
  return traced;
}

void expectOnlyDeclared(const TracedBake& traced, const std::set<std::string>& inputs,
                        const std::set<std::string>& outputs) {
  EXPECT_EQ(traced.read, inputs) << "the bake read files it was not given";
  std::set<std::string> temporaries, renames, folders;
  for (const std::string& output : outputs) {
    folders.insert(fs::path(output).parent_path().string());
    bool found = false;
    for (const std::string& written : traced.written)
      if (written.rfind(output + ".tmp-", 0) == 0) {
        temporaries.insert(written);
        renames.insert(output + " <- " + written);
        found = true;
      }
    EXPECT_TRUE(found) << output << " was not written through a temporary file beside it";
  }
  EXPECT_EQ(traced.written, temporaries) << "the bake wrote files it does not declare";
  EXPECT_EQ(traced.renamedOnto, renames) << "an output did not appear by one rename";
  for (const std::string& folder : traced.folders) EXPECT_TRUE(folders.count(folder)) << folder;
  for (const std::string& line : traced.other) ADD_FAILURE() << "unexpected file operation: " << line;
}

TEST_F(HermeticBake, ReadsOnlyItsInputsAndWritesOnlyItsOutputs) {
  if (std::string(STRACE_EXE).empty() || !fs::exists(STRACE_EXE)) GTEST_SKIP() << "strace is not installed";
  const fs::path asset = dir_ / "a.cubist", report = dir_ / "a.json";
  std::vector<std::string> args = inputs(kMesh, kPolycube, kStrokes);
  args.insert(args.end(), kQuick.begin(), kQuick.end());
  args.insert(args.end(), {"-o", asset.string(), "--report", report.string()});
  expectOnlyDeclared(traceBake(dir_, args), {kMesh.string(), kPolycube.string(), kStrokes.string()},
                     {asset.string(), report.string()});

  const fs::path automatic = dir_ / "auto.cubist";
  expectOnlyDeclared(traceBake(dir_, {"--mesh", kMesh.string(), "--levels", "2", "--base-faces", "100", "-o",
                                      automatic.string()}),
                     {kMesh.string()},
                     {automatic.string(), (dir_ / "auto.polycube.json").string(),
                      (dir_ / "auto.strokes.json").string()});
  std::set<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir_)) left.insert(entry.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{"a.cubist", "a.json", "auto.cubist", "auto.polycube.json",
                                         "auto.strokes.json", "strace.log"}));
}

}  // namespace
