// ParticleBudget: the count policy, on numbers worked out by hand.
// Budget 1000 B -> usable 700 B minus the reserve.
#include "core/filter/particle_budget.h"

#include <gtest/gtest.h>

namespace rbpf {
namespace {

TEST(ParticleBudgetTest, DisabledKeepsTheRequestedCount) {
  const ParticleBudget b(0, 30);
  EXPECT_FALSE(b.enabled());
  EXPECT_EQ(30, b.next_count(1ull << 40, 0, 30));
}

TEST(ParticleBudgetTest, UsableIsSeventyPercentLessTheReserve) {
  const ParticleBudget b(1000, 30);
  EXPECT_EQ(700u, b.usable_bytes(0));
  EXPECT_EQ(600u, b.usable_bytes(100));
  EXPECT_EQ(0u, b.usable_bytes(900));  // reserve larger than the share
}

// 64-bit sizes on every target: on a 32-bit board (size_t of 4 bytes) a
// budget of 8 GiB wrapped to 0, "no budget", and 4.5 GiB to 512 MiB.
TEST(ParticleBudgetTest, BudgetsAbove4GiBDoNotWrap) {
  const uint64_t gib = 1ull << 30;
  const ParticleBudget b(8 * gib, 30);
  EXPECT_TRUE(b.enabled());
  EXPECT_EQ(8 * gib / 10 * 7, b.usable_bytes(0));  // 5.6 GiB
  EXPECT_EQ(30, b.next_count(5 * gib, 0, 30));      // under the usable share
  EXPECT_LT(b.next_count(7 * gib, 0, 30), 30);      // over it
  EXPECT_EQ(gib / 2 * 9 / 10 * 7, ParticleBudget(gib / 2 * 9, 30).usable_bytes(0));
}

TEST(ParticleBudgetTest, OverBudgetLowersInProportion) {
  const ParticleBudget b(1000, 100);
  // held 1000 > usable 700: 100 * 0.7 * 0.9 = 63.
  EXPECT_EQ(63, b.next_count(1000, 0, 100));
  // Just over: 100 * 700 / 701 * 0.9 = 89.9 -> 89 (the 10% is headroom).
  EXPECT_EQ(89, b.next_count(701, 0, 100));
  // Proportional rounding to the same count still removes one.
  EXPECT_EQ(1, b.next_count(701, 0, 2));
}

TEST(ParticleBudgetTest, NeverMoreThanHalvedNorBelowOne) {
  const ParticleBudget b(1000, 100);
  EXPECT_EQ(50, b.next_count(100000, 0, 100));  // proportional would be 0
  EXPECT_EQ(1, b.next_count(100000, 0, 2));
  EXPECT_EQ(1, b.next_count(100000, 0, 1));
  EXPECT_EQ(1, b.next_count(100000, 900, 1));  // no usable memory at all
}

TEST(ParticleBudgetTest, GrowsBackByAQuarterUpToTheRequest) {
  const ParticleBudget b(1000, 100);
  EXPECT_EQ(50, b.next_count(419, 0, 40));   // < 0.6 * 700 = 420: 40 + 10
  EXPECT_EQ(40, b.next_count(420, 0, 40));   // not well below: keep
  EXPECT_EQ(100, b.next_count(10, 0, 90));   // capped at the requested 100
  EXPECT_EQ(4, b.next_count(10, 0, 3));      // grows by at least one
  EXPECT_EQ(100, b.next_count(10, 0, 100));  // at the request: stays
}

}  // namespace
}  // namespace rbpf
