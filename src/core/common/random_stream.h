// RandomStream: a small, seedable, platform-independent random generator.
//
// Determinism by design: a stream is identified by (run seed, stream id,
// step), e.g. (seed, particle index, scan number), so a particle's draws do not
// depend on which thread runs it or in what order. SplitMix64 (Steele et al.,
// "Fast splittable pseudorandom number generators", OOPSLA 2014) is used as both
// the key mixer and the generator; Gaussians come from Box–Muller, so the same
// seed gives the same numbers with any C++ standard library.
#pragma once

#include <cmath>
#include <cstdint>

namespace rbpf {

class RandomStream {
 public:
  RandomStream(uint64_t seed, uint64_t stream, uint64_t step) {
    state_ = mix(seed ^ 0x6a09e667f3bcc908ull);
    state_ = mix(state_ ^ stream);
    state_ = mix(state_ ^ step);
  }

  uint64_t next_u64() {
    state_ += 0x9e3779b97f4a7c15ull;
    return mix(state_);
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Standard normal N(0, 1).
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * 3.14159265358979323846 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  // N(0, sigma^2); sigma == 0 gives exactly 0 (and draws nothing).
  double gaussian(double sigma) { return sigma == 0.0 ? 0.0 : sigma * gaussian(); }

 private:
  static uint64_t mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

  uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rbpf
