// Weights and resampling: normalize_log_weights, effective_sample_size and
// low_variance_resample on hand-computed cases, plus the invariants of the
// resampler (count indices, ascending, zero weights never picked, each index
// drawn floor or ceil of count * w_i times).
#include "core/filter/resampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/random_stream.h"

namespace rbpf {
namespace {

TEST(ResamplerTest, NormalizeLogWeightsByHand) {
  // exp({0, ln 2}) = {1, 2}: normalised {1/3, 2/3}.
  const std::vector<double> w = normalize_log_weights({0.0, std::log(2.0)}, 1.0);
  ASSERT_EQ(2u, w.size());
  EXPECT_NEAR(1.0 / 3, w[0], 1e-15);
  EXPECT_NEAR(2.0 / 3, w[1], 1e-15);
  // Gain 1/2 takes the square root of the ratio: {1, sqrt 2} / (1 + sqrt 2).
  const std::vector<double> half = normalize_log_weights({0.0, std::log(2.0)}, 0.5);
  EXPECT_NEAR(1.0 / (1.0 + std::sqrt(2.0)), half[0], 1e-15);
  EXPECT_NEAR(std::sqrt(2.0) / (1.0 + std::sqrt(2.0)), half[1], 1e-15);
  // Only differences matter: adding a constant changes nothing.
  const std::vector<double> shifted = normalize_log_weights({-700.0, -700.0 + std::log(2.0)}, 1.0);
  EXPECT_NEAR(1.0 / 3, shifted[0], 1e-12);
  EXPECT_NEAR(2.0 / 3, shifted[1], 1e-12);
  // Gain 0 flattens everything to uniform.
  const std::vector<double> flat = normalize_log_weights({-5.0, 3.0, 0.0, 100.0}, 0.0);
  for (double x : flat) EXPECT_DOUBLE_EQ(0.25, x);
}

TEST(ResamplerTest, NormalizeLogWeightsDoesNotUnderflow) {
  // Log-likelihoods of -1000 and -1001 would both underflow exp(); relative to
  // the maximum they are {1, e^-1}: weights {1, 1/e} / (1 + 1/e).
  const std::vector<double> w = normalize_log_weights({-1000.0, -1001.0}, 1.0);
  const double e1 = std::exp(-1.0);
  EXPECT_NEAR(1.0 / (1.0 + e1), w[0], 1e-15);
  EXPECT_NEAR(e1 / (1.0 + e1), w[1], 1e-15);
  // A hopeless particle gets weight 0, the others share the mass.
  const std::vector<double> v = normalize_log_weights({0.0, -1e6, 0.0}, 1.0);
  EXPECT_DOUBLE_EQ(0.5, v[0]);
  EXPECT_EQ(0.0, v[1]);
  EXPECT_DOUBLE_EQ(0.5, v[2]);
  EXPECT_TRUE(normalize_log_weights({}, 1.0).empty());
}

TEST(ResamplerTest, EffectiveSampleSize) {
  // Neff = 1 / Σ w²: N for uniform weights, 1 for a single particle, 2 for two halves.
  for (int n : {1, 2, 7, 30}) {
    const std::vector<double> uniform(static_cast<size_t>(n), 1.0 / n);
    EXPECT_NEAR(n, effective_sample_size(uniform), 1e-12) << n;
  }
  EXPECT_DOUBLE_EQ(1.0, effective_sample_size({0.0, 1.0, 0.0, 0.0}));
  EXPECT_DOUBLE_EQ(2.0, effective_sample_size({0.5, 0.0, 0.5, 0.0}));
  // {0.5, 0.25, 0.25}: Σ w² = 0.375, Neff = 8/3.
  EXPECT_NEAR(8.0 / 3, effective_sample_size({0.5, 0.25, 0.25}), 1e-12);
  EXPECT_EQ(0.0, effective_sample_size({}));
}

TEST(ResamplerTest, LowVarianceResampleByHand) {
  // w = {0.5, 0.25, 0.25}, 4 draws, step 1/4, targets (u0 + k) / 4 with u0 = 0.5:
  // 0.125 and 0.375 fall in [0, 0.5) -> 0; 0.625 in [0.5, 0.75) -> 1;
  // 0.875 in [0.75, 1) -> 2.
  EXPECT_EQ((std::vector<int>{0, 0, 1, 2}), low_variance_resample({0.5, 0.25, 0.25}, 4, 0.5));
  // w = {0.1, 0.4, 0.5}, 2 draws, step 1/2: u0 = 0.1 gives targets 0.05 (in
  // [0, 0.1) -> 0) and 0.55 (in [0.5, 1) -> 2); u0 = 0.5 gives 0.25 -> 1 and 0.75 -> 2.
  EXPECT_EQ((std::vector<int>{0, 2}), low_variance_resample({0.1, 0.4, 0.5}, 2, 0.1));
  EXPECT_EQ((std::vector<int>{1, 2}), low_variance_resample({0.1, 0.4, 0.5}, 2, 0.5));
  // Unnormalised weights are fine: {1, 2, 1}, total 4, step 1, targets 0.5 ..
  // 3.5 -> {0, 1, 1, 2}.
  EXPECT_EQ((std::vector<int>{0, 1, 1, 2}), low_variance_resample({1.0, 2.0, 1.0}, 4, 0.5));
  // More draws than particles: uniform weights give each index count / N times.
  EXPECT_EQ((std::vector<int>{0, 0, 1, 1, 2, 2}),
            low_variance_resample({1.0 / 3, 1.0 / 3, 1.0 / 3}, 6, 0.5));
  // A one-hot weight vector picks only that particle.
  EXPECT_EQ((std::vector<int>{2, 2, 2}), low_variance_resample({0.0, 0.0, 1.0, 0.0}, 3, 0.7));
  // Degenerate requests.
  EXPECT_TRUE(low_variance_resample({}, 3, 0.5).empty());
  EXPECT_TRUE(low_variance_resample({1.0}, 0, 0.5).empty());
}

// Checks the resampler's invariants for one input.
void check_invariants(const std::vector<double>& w, int count, double u0) {
  SCOPED_TRACE(::testing::Message() << "count " << count << ", u0 " << u0);
  const std::vector<int> picked = low_variance_resample(w, count, u0);
  ASSERT_EQ(static_cast<size_t>(count), picked.size());
  ASSERT_TRUE(std::is_sorted(picked.begin(), picked.end()));
  double total = 0.0;
  for (double x : w) total += x;
  for (size_t i = 0; i < w.size(); ++i) {
    const auto n = std::count(picked.begin(), picked.end(), static_cast<int>(i));
    if (w[i] == 0.0) {
      ASSERT_EQ(0, n) << "zero-weight particle " << i << " was picked";
    } else {
      // Low variance: the targets are count evenly spaced points, so an
      // interval of length w_i holds floor or ceil of count w_i / total of them.
      const double expected = count * w[i] / total;
      ASSERT_LE(std::fabs(static_cast<double>(n) - expected), 1.0 + 1e-9)
          << "particle " << i << " picked " << n << " times, expected ~" << expected;
    }
  }
}

TEST(ResamplerTest, InvariantsOnRandomWeights) {
  RandomStream rng(99, 0, 0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng.uniform() * 40);
    std::vector<double> w(static_cast<size_t>(n));
    for (double& x : w) x = rng.uniform() < 0.3 ? 0.0 : rng.uniform();  // ~30 % zeros
    w[static_cast<size_t>(rng.uniform() * n)] = 0.5;  // at least one non-zero
    for (int count : {1, 5, 30, 100})
      for (double u0 : {0.0, rng.uniform(), 0.5, 0.999999}) check_invariants(w, count, u0);
  }
}

// DISABLED: fails against src/core/filter/resampler.cpp as of this writing. The
// targets are accumulated by repeated `target += step`, so with u0 close to 1
// the last target can round above the total; the fallback loop then appends
// w.size() - 1 whatever its weight. Enable once the fallback picks the last
// particle with a non-zero weight (or the targets are computed as (u0 + k) * step
// and clamped).
TEST(ResamplerTest, ZeroWeightAtTheEndIsNeverPicked) {
  // By hand: w = {0.5, 0.5, 0}, 9 draws, u0 = 1 - 2^-53 (the largest value
  // uniform() returns). Targets (u0 + k) / 9: k = 0..3 are below 4/9 < 0.5 ->
  // particle 0; k = 4..8 lie in [5/9 - ε, 1 - ε/9] -> particle 1. Particle 2 has
  // no mass and must not appear.
  const double u0_max = 1.0 - 0x1.0p-53;
  EXPECT_EQ((std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 1}),
            low_variance_resample({0.5, 0.5, 0.0}, 9, u0_max));
  // The same with more particles and draws.
  for (int n : {3, 10, 30, 100}) {
    std::vector<double> w(static_cast<size_t>(n), 0.0);
    for (int i = 0; i + 1 < n; ++i) w[static_cast<size_t>(i)] = 1.0 / (n - 1);
    for (int count : {n, 3 * n, 1000, 10000}) check_invariants(w, count, u0_max);
  }
}

}  // namespace
}  // namespace rbpf
