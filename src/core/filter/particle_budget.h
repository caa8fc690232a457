// ParticleBudget: how many particles fit in a memory budget.
//
// The filter reports the bytes it holds after every update (FilterMemory) and
// a reserve for what it still has to build (the output map). When that would
// pass the usable share of the budget, the count for the next resampling is
// lowered in proportion (at most halved at once, never below 1); when memory
// is well below it, the count grows back by a quarter at a time toward the
// requested N. The filter resamples to a lower count at its next update, by
// low-variance resampling on the weights (lineages survive in proportion to
// their weight, as at any resampling).
#pragma once

#include <cstdint>

namespace rbpf {

class ParticleBudget {
 public:
  // budget_bytes == 0: no budget. Sizes are 64-bit on every target: on a
  // 32-bit board a budget of 4 GiB or more must not wrap to a small one.
  ParticleBudget(uint64_t budget_bytes, int requested_particles)
      : budget_bytes_(budget_bytes), requested_(requested_particles) {}

  bool enabled() const { return budget_bytes_ > 0; }
  // Bytes the filter's own structures may use: 70% of the budget (the rest
  // covers the program, the allocator's slack and fragmentation, and
  // transient buffers: peak RSS runs well above the filter's own bytes)
  // minus the reserve (docs/design/memory.md).
  uint64_t usable_bytes(uint64_t reserve_bytes) const;
  // The particle count to resample to next; held_bytes is what the filter
  // expects to hold after the next update.
  int next_count(uint64_t held_bytes, uint64_t reserve_bytes, int current) const;
  // The planner the filter calls after each update with what it holds now:
  // the next update will add about what this one did (new copy-on-write
  // tiles), so it decides on held + that growth. set_baseline() gives the
  // memory before the first update (its growth is measured from there).
  int plan(uint64_t held_bytes, uint64_t reserve_bytes, int current);
  void set_baseline(uint64_t held_bytes) { last_held_bytes_ = held_bytes; }

 private:
  uint64_t last_held_bytes_ = 0;
  uint64_t budget_bytes_;
  int requested_;
};

}  // namespace rbpf
