#include "cubist/baker/common/stage_timer.h"

#include <sys/resource.h>

#include <cstdio>

namespace cubist {

double peakResidentMemoryMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

void StageTimer::begin(std::string name) {
  current_ = std::move(name);
  start_ = std::chrono::steady_clock::now();
  if (showProgress_) std::fprintf(stderr, "cubist-bake: %s...\n", current_.c_str());
  if (onStage_) onStage_(current_);
}

void StageTimer::end() {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  records_.push_back({current_, seconds, peakResidentMemoryMiB()});
}

double StageTimer::totalSeconds() const {
  double total = 0.0;
  for (const StageRecord& r : records_) total += r.seconds;
  return total;
}

}  // namespace cubist
