#pragma once
// Internal to the baker: a parallel loop that collects what it finds, in a fixed order.
#include <cstddef>
#include <vector>

#include <omp.h>

namespace cubist::detail {

// Runs each(state, i, found) for i in [0, n) on OpenMP's threads, every thread with its own
// state from makeState() (a coherent closest-point query, say) and its own list, and returns
// the lists joined in thread order: with the static schedule that is the order of i, whatever
// the thread count.
template <typename T, typename MakeState, typename Each>
std::vector<T> gatherInParallel(std::size_t n, MakeState makeState, Each each) {
  std::vector<std::vector<T>> perThread(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  {
    auto state = makeState();
    std::vector<T>& found = perThread[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) each(state, i, found);
  }
  std::vector<T> all;
  for (const std::vector<T>& part : perThread) all.insert(all.end(), part.begin(), part.end());
  return all;
}

}  // namespace cubist::detail
