#include "golden.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "runtime_test_support.h"

namespace cubist::test {

void checkGolden(const GoldenCase& c) {
  const std::filesystem::path rendered = runtimeOutputDir() / (c.name + ".png");
  std::filesystem::remove(rendered);
  std::vector<std::string> args = {c.asset.string(), "--headless", "--validate", "-o", rendered.string()};
  args.insert(args.end(), c.viewArgs.begin(), c.viewArgs.end());
  if (c.stats) args.push_back("--stats");
  ProcessResult run = runViewer(args);
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "") << "cubist-view must be silent with validation on";
  const std::string first = rendered.string() + "\n";
  if (c.stats) {
    ASSERT_EQ(run.out.rfind(first, 0), 0u) << run.out;
    *c.stats = run.out.substr(first.size());
  } else {
    EXPECT_EQ(run.out, first);
  }
  ASSERT_TRUE(std::filesystem::exists(rendered));

  const std::filesystem::path golden = std::filesystem::path(CUBIST_SOURCE_DIR) / "tests/golden" / (c.name + ".png");
  const char* update = std::getenv("CUBIST_UPDATE_GOLDENS");
  if (update && std::string(update) == "1") {
    std::filesystem::copy_file(rendered, golden, std::filesystem::copy_options::overwrite_existing);
    std::cout << "updated " << golden.string() << '\n';
    return;
  }
  ImageComparison comparison = compareToGolden(rendered, golden, c.tolerance, runtimeOutputDir(), c.name);
  EXPECT_TRUE(comparison.passed) << comparison.summary;
  std::cout << comparison.summary << '\n';
}

}  // namespace cubist::test
