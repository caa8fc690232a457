// The simulator's random numbers: xoshiro256** (Blackman & Vigna) seeded
// through splitmix64, with a Box-Muller Gaussian. Self-contained on purpose:
// std::random_device is nondeterministic and std::normal_distribution is
// implementation-defined, so neither could give byte-identical logs.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/common/pose.h"

namespace rbpf::sim_detail {

class Rng {
 public:
  // Independent streams for one seed: e.g. odometry and laser noise, so that
  // changing the beam count does not change the odometry.
  Rng(uint64_t seed, uint64_t stream) {
    uint64_t x = seed ^ (0x9E3779B97F4A7C15ULL * (stream + 1));
    for (uint64_t& s : s_) s = splitmix64(x);
  }

  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in (0, 1] from the top 53 bits (never 0, so log() is finite).
  double uniform() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }

  // Standard normal by Box-Muller (the cosine half of the pair).
  double gaussian() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix64(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  uint64_t s_[4];
};

}  // namespace rbpf::sim_detail
