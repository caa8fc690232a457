// RandomStream: keyed determinism, independence of keys, the ranges and the
// moments of uniform() and gaussian(), and gaussian(0) drawing nothing.
#include "core/common/random_stream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace rbpf {
namespace {

std::vector<uint64_t> draws(uint64_t seed, uint64_t stream, uint64_t step, int n) {
  RandomStream rng(seed, stream, step);
  std::vector<uint64_t> out;
  for (int i = 0; i < n; ++i) out.push_back(rng.next_u64());
  return out;
}

TEST(RandomStreamTest, SameKeySameSequence) {
  EXPECT_EQ(draws(42, 7, 3, 1000), draws(42, 7, 3, 1000));
  RandomStream a(1, 2, 3), b(1, 2, 3);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.uniform(), b.uniform());
    ASSERT_EQ(a.gaussian(), b.gaussian());
  }
}

TEST(RandomStreamTest, GoldenValues) {
  // SplitMix64 keyed as documented; these values come from an independent
  // Python transcription of the algorithm, so a change in the key derivation
  // (which would change every result of the filter) is caught here.
  EXPECT_EQ(draws(0, 0, 0, 3),
            (std::vector<uint64_t>{0xe27addb6c29bc661ull, 0x86da506440fe0bd5ull,
                                   0xd060faea02b5ae4full}));
  EXPECT_EQ(draws(42, 7, 3, 3),
            (std::vector<uint64_t>{0x63ab9bf9353d4fb8ull, 0x084dac1245d0c953ull,
                                   0x28e18702964792eaull}));
}

TEST(RandomStreamTest, DifferentKeysDifferentSequences) {
  const std::vector<uint64_t> base = draws(5, 10, 20, 8);
  EXPECT_NE(base, draws(6, 10, 20, 8));   // seed
  EXPECT_NE(base, draws(5, 11, 20, 8));   // particle id
  EXPECT_NE(base, draws(5, 10, 21, 8));   // step
  EXPECT_NE(base, draws(5, 20, 10, 8));   // stream and step are not interchangeable
  // The first draw of each of 100 x 100 (particle, step) keys is distinct: the
  // keys do not collide in a way a filter run would notice.
  std::set<uint64_t> firsts;
  for (uint64_t particle = 0; particle < 100; ++particle)
    for (uint64_t step = 0; step < 100; ++step) firsts.insert(draws(5, particle, step, 1)[0]);
  EXPECT_EQ(10000u, firsts.size());
}

TEST(RandomStreamTest, UniformInHalfOpenUnitInterval) {
  RandomStream rng(123, 0, 0);
  constexpr int kN = 100000;
  double sum = 0.0;
  int below_tenth = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    below_tenth += u < 0.1;
  }
  // Mean 1/2 with standard error sqrt(1/12 / kN) = 0.0009: 0.005 is > 5 sigma.
  EXPECT_NEAR(0.5, sum / kN, 0.005);
  // P(u < 0.1) = 0.1, standard error sqrt(0.09 / kN) = 0.00095.
  EXPECT_NEAR(0.1, static_cast<double>(below_tenth) / kN, 0.005);
}

TEST(RandomStreamTest, GaussianMoments) {
  RandomStream rng(2024, 3, 9);
  constexpr int kN = 100000;
  double sum = 0.0, sum_sq = 0.0, sum_4 = 0.0;
  int within_one = 0;
  for (int i = 0; i < kN; ++i) {
    const double g = rng.gaussian();
    ASSERT_TRUE(std::isfinite(g));
    sum += g;
    sum_sq += g * g;
    sum_4 += g * g * g * g;
    within_one += std::fabs(g) < 1.0;
  }
  const double mean = sum / kN;
  const double var = sum_sq / kN - mean * mean;
  // Standard error of the mean: 1/sqrt(kN) = 0.0032; of the std: 1/sqrt(2 kN) = 0.0022.
  EXPECT_NEAR(0.0, mean, 0.015);
  EXPECT_NEAR(1.0, std::sqrt(var), 0.01);
  // Fourth moment 3 (standard error sqrt(96 / kN) = 0.031): Gaussian, not just unit variance.
  EXPECT_NEAR(3.0, sum_4 / kN, 0.15);
  // P(|g| < 1) = 0.6827, standard error 0.0015.
  EXPECT_NEAR(0.6827, static_cast<double>(within_one) / kN, 0.0075);
}

TEST(RandomStreamTest, GaussianSigmaScales) {
  RandomStream a(9, 9, 9), b(9, 9, 9);
  for (int i = 0; i < 100; ++i) ASSERT_DOUBLE_EQ(0.25 * a.gaussian(), b.gaussian(0.25));
}

TEST(RandomStreamTest, GaussianOfZeroSigmaIsExactlyZeroAndDrawsNothing) {
  RandomStream rng(77, 1, 2), fresh(77, 1, 2);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(0.0, rng.gaussian(0.0));
  // Nothing was consumed: the stream continues exactly as a fresh one.
  EXPECT_EQ(fresh.next_u64(), rng.next_u64());
}

}  // namespace
}  // namespace rbpf
