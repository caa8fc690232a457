#include "core/filter/particle_budget.h"

#include <algorithm>

namespace rbpf {

uint64_t ParticleBudget::usable_bytes(uint64_t reserve_bytes) const {
  const uint64_t share = budget_bytes_ / 10 * 7;
  return share > reserve_bytes ? share - reserve_bytes : 0;
}

int ParticleBudget::next_count(uint64_t held_bytes, uint64_t reserve_bytes, int current) const {
  if (!enabled()) return requested_;
  const double usable = static_cast<double>(usable_bytes(reserve_bytes));
  const double held = static_cast<double>(held_bytes);
  if (held > usable) {
    const int proportional = static_cast<int>(current * (usable / held) * 0.9);
    // Never below 1; never more than halved in one step; at least one fewer.
    return std::max({1, current / 2, std::min(proportional, current - 1)});
  }
  if (current < requested_ && held < 0.6 * usable)
    return std::min(requested_, current + std::max(1, current / 4));
  return current;
}

int ParticleBudget::plan(uint64_t held_bytes, uint64_t reserve_bytes, int current) {
  const uint64_t growth = held_bytes > last_held_bytes_ ? held_bytes - last_held_bytes_ : 0;
  last_held_bytes_ = held_bytes;
  return next_count(held_bytes + growth, reserve_bytes, current);
}

}  // namespace rbpf
