#pragma once
// One golden case: render an asset headless through cubist-view (validation on), then
// compare against tests/golden/<name>.png. With CUBIST_UPDATE_GOLDENS=1 in the environment
// (tools/update-goldens sets it) the rendering replaces the golden instead.
#include <filesystem>
#include <string>
#include <vector>

#include "image_compare.h"

namespace cubist::test {

struct GoldenCase {
  std::string name;  // file stem in tests/golden/
  std::filesystem::path asset;
  std::vector<std::string> viewArgs;  // besides --headless -o --validate
  ImageTolerance tolerance;
  // When given: the run also prints --stats, and its JSON line is stored here.
  std::string* stats = nullptr;
};

// Adds gtest failures for a failed run, validation messages, or a mismatch.
void checkGolden(const GoldenCase& c);

}  // namespace cubist::test
