#pragma once
// Runs an executable of the project the way a user would, capturing exit code and output.
#include <string>
#include <vector>

namespace cubist::test {

struct ProcessResult {
  int exitCode = -1;
  std::string output;  // stdout and stderr, interleaved
};

ProcessResult runProcess(const std::vector<std::string>& arguments);

}  // namespace cubist::test
