#pragma once
// How many threads a bake may use, process-wide: OpenMP's loops and Embree's BVH builds both
// follow it, so that an asset build can run several bakes side by side without
// oversubscribing the cores (cubist-bake --threads, cubist_bake()'s CUBIST_BAKE_THREADS).
// The count never changes a bake's bytes: every parallel sum is taken in fixed blocks.
namespace cubist {

// At most `threads` threads from now on (>= 1). Until it is called, OpenMP's default holds
// (OMP_NUM_THREADS, else every core) and Embree uses every core.
void setBakeThreads(int threads);

// The count set by setBakeThreads, or 0 where it was never called.
int bakeThreads();

}  // namespace cubist
