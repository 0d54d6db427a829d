#pragma once
// The Khronos glTF-Validator on a file Cubist wrote: the npm module gltf-validator, run under
// Node.js by tests/support/validate_gltf.js (both installed by tools/bootstrap).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "run_process.h"

namespace cubist::test {

// Fails the test where the validator reports an error (its report is in the message) or
// cannot run.
inline void expectValidGltf(const std::filesystem::path& file) {
  ASSERT_FALSE(std::string(CUBIST_NODE).empty())
      << "Node.js is needed to run the glTF-Validator on " << file << " (tools/bootstrap installs it)";
  const ProcessResult result =
      runProcess({CUBIST_NODE, std::string(CUBIST_SOURCE_DIR) + "/tests/support/validate_gltf.js", file.string()});
  EXPECT_EQ(result.exitCode, 0) << "glTF-Validator on " << file << ":\n" << result.output;
}

}  // namespace cubist::test
