#include "cubist/baker/common/threads.h"

#include <omp.h>

#include <atomic>

#include "cubist/engine/error.h"

namespace cubist {
namespace {

std::atomic<int> g_threads{0};

}  // namespace

void setBakeThreads(int threads) {
  CUBIST_ASSERT(threads >= 1, "setBakeThreads needs at least one thread");
  g_threads = threads;
  omp_set_num_threads(threads);
}

int bakeThreads() { return g_threads; }

}  // namespace cubist
