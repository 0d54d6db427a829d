#pragma once
// What the command-line tests share around cubist-bake: a fresh output folder per test, a bake
// into it that gives its report.json, and a file's bytes. Header-only: CUBIST_BAKE_EXE and
// CUBIST_TEST_OUTPUT_DIR are each test target's own definitions.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_process.h"

namespace cubist::test {

// <test output>/<group>/<name>, emptied.
inline std::filesystem::path freshTestDir(const std::string& group, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(CUBIST_TEST_OUTPUT_DIR) / group / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// cubist-bake with `args`, writing out.cubist and report.json into `dir`; the report, or null
// (and a test failure) when the bake fails.
inline nlohmann::json bakeReport(const std::filesystem::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), CUBIST_BAKE_EXE);
  args.insert(args.end(), {"-o", (dir / "out.cubist").string(), "--report", (dir / "report.json").string()});
  const ProcessResult result = runProcess(args);
  EXPECT_EQ(result.exitCode, 0) << result.output;
  if (result.exitCode != 0) return nullptr;
  return nlohmann::json::parse(fileBytes(dir / "report.json"));
}

}  // namespace cubist::test
