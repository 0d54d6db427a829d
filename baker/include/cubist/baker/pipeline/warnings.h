#pragma once
// The one channel for a bake's warnings: each is printed at once (so a long bake shows it while
// it runs) and kept, for report.json's "warnings".
#include <cstdio>
#include <string>
#include <vector>

namespace cubist {

class WarningSink {
public:
  explicit WarningSink(std::FILE* echo = nullptr) : echo_(echo) {}
  void warn(const std::string& message) {
    if (echo_) std::fprintf(echo_, "cubist-bake: warning: %s\n", message.c_str());
    messages_.push_back(message);
  }
  // Kept without printing: a warning already printed by another sink.
  void record(const std::string& message) { messages_.push_back(message); }
  const std::vector<std::string>& messages() const { return messages_; }
  std::FILE* echo() const { return echo_; }

private:
  std::FILE* echo_;
  std::vector<std::string> messages_;
};

}  // namespace cubist
