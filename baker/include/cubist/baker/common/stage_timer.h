#pragma once
// Per-stage wall time and peak resident memory, for report.json and tools/bench.
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace cubist {

struct StageRecord {
  std::string name;
  double seconds = 0.0;
  double peakMemoryMiB = 0.0;  // the process's peak resident set at the end of the stage
};

class StageTimer {
public:
  // `onStage` (may be empty) hears each stage's name as it begins: an application's progress.
  explicit StageTimer(bool showProgress, std::function<void(const std::string&)> onStage = {})
      : showProgress_(showProgress), onStage_(std::move(onStage)) {}
  void begin(std::string name);
  void end();
  const std::vector<StageRecord>& records() const { return records_; }
  double totalSeconds() const;

private:
  bool showProgress_;
  std::function<void(const std::string&)> onStage_;
  std::string current_;
  std::chrono::steady_clock::time_point start_;
  std::vector<StageRecord> records_;
};

double peakResidentMemoryMiB();

// One stage of `timer` (if any) for the scope's lifetime.
class StageScope {
public:
  StageScope(StageTimer* timer, std::string name) : timer_(timer) {
    if (timer_) timer_->begin(std::move(name));
  }
  ~StageScope() {
    if (timer_) timer_->end();
  }
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

private:
  StageTimer* timer_;
};

}  // namespace cubist
