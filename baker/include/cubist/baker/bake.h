#pragma once
// The cubist-bake pipeline as a library call, so tests and tools can drive it directly.
#include <filesystem>
#include <optional>
#include <string>

namespace cubist {

struct BakeOptions {
  std::filesystem::path meshPath;
  std::filesystem::path polycubePath;
  std::optional<std::filesystem::path> strokesPath;
  std::filesystem::path outputPath;
  std::optional<std::filesystem::path> reportPath;
  std::optional<std::filesystem::path> debugDir;
  bool fillHoles = false;
  bool largestComponent = false;
  double snapToleranceFraction = 0.02;
  bool showProgress = false;  // one line per stage on stderr (only when it is a terminal)
};

// Runs every stage that exists, then writes the asset (and the report) atomically.
// Throws InputError for bad input; on any error nothing is left at the output paths.
void runBake(const BakeOptions& options);

}  // namespace cubist
