// parallel_for: the filter's OpenMP loops over particles, with exceptions
// carried out of the parallel region.
//
// An exception must not leave an OpenMP region: the runtime terminates the
// program, and a run that ran out of memory (std::bad_alloc from a tile copy)
// would lose everything it had mapped. Here each iteration's exception is
// caught; the iterations not yet started are skipped; after the loop the
// exception of the lowest index that threw is rethrown on the calling thread.
// What the iterations that ran did stays done (the caller decides what state
// that leaves).
//
// body(i) runs for each i in [0, n): on up to `num_threads` threads when
// `parallel` holds, else in order on the calling thread. Bodies must not
// depend on which thread runs them (results are then the same for any thread
// count). kStatic splits [0, n) into equal contiguous chunks, kDynamic hands
// out one index at a time (for uneven work, like scan matching).
#pragma once

#include <atomic>
#include <exception>

namespace rbpf {

enum class Schedule { kStatic, kDynamic };

template <typename Body>
void parallel_for(int n, int num_threads, bool parallel, Schedule schedule, Body&& body) {
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  int error_index = n;
  auto run = [&](int i) {
    if (failed.load(std::memory_order_relaxed)) return;
    try {
      body(i);
    } catch (...) {
      failed.store(true, std::memory_order_relaxed);
#pragma omp critical(rbpf_parallel_for_error)
      {
        if (i < error_index) {
          error_index = i;
          error = std::current_exception();
        }
      }
    }
  };
  if (num_threads < 1) num_threads = 1;
  if (schedule == Schedule::kDynamic) {
#pragma omp parallel for num_threads(num_threads) schedule(dynamic, 1) if (parallel)
    for (int i = 0; i < n; ++i) run(i);
  } else {
#pragma omp parallel for num_threads(num_threads) schedule(static) if (parallel)
    for (int i = 0; i < n; ++i) run(i);
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace rbpf
