#pragma once
// Shared by the runtime tests: a generated asset that needs no baker, and a way to run
// cubist-view as a user would (a child process, with validation on).
#include <filesystem>
#include <string>
#include <vector>

#include "cubist/engine/asset.h"

namespace cubist::test {

// An L-shaped polycube (5 cells, base_split 2: 88 quads) turned into an asset through the
// engine's real polycube surface builder. Non-symmetric, with concave edges, so a wrong
// winding, normal or camera shows up.
Asset lShapeAsset();

// A tripod polycube (a corner cube with one arm along each axis, base_split 2): its base
// mesh has extraordinary vertices of valence 3, 5 and 6 beside regular ones.
Asset tripodAsset();

// Points XDG_RUNTIME_DIR of this process at a private folder made once (headless Vulkan wants
// a writable one); throws std::runtime_error when it cannot be made.
void useTemporaryRuntimeDir();

// CUBIST_TEST_OUTPUT_DIR/runtime, created on first use.
std::filesystem::path runtimeOutputDir();

// Writes `asset` (with writeAsset) into runtimeOutputDir() and returns its path.
std::filesystem::path writeTestAsset(const std::string& fileName, const Asset& asset);

struct ProcessResult {
  int exitCode = -1;
  std::string out;
  std::string err;
  // Non-empty lines of err.
  std::vector<std::string> errLines() const;
};

// RGBA8 pixels, rows top to bottom.
struct PngPixels {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgba;
  const unsigned char* at(int x, int y) const { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

// Reads a PNG that cubist-view wrote (RGB or RGBA, 8 bits); throws when it cannot.
PngPixels readPng(const std::filesystem::path& path);

// xvfb-run as CMake found it exists (the windowed tests skip without it).
bool xvfbRunAvailable();

// Runs cubist-view with `args`, XDG_RUNTIME_DIR set to a private temporary folder and
// CUBIST_VALIDATION unset (tests pass --validate themselves). With `underXvfb`, the
// command runs under `xvfb-run -a` so the windowed path has a display.
ProcessResult runViewer(const std::vector<std::string>& args, bool underXvfb = false);
// The same for any program: `command` is the executable and its arguments.
ProcessResult runProgram(const std::vector<std::string>& command);

}  // namespace cubist::test
