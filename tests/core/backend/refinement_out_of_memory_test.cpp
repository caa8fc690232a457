// SlamPipeline::finish when memory runs out. With failing_new.h's operator
// new (std::bad_alloc at the k-th allocation from now, on whichever thread
// makes it), for ~30 values of k spread over the path refinement's
// allocations (its folds' maps and climbs on two threads, then the rebase of
// each round), finish() must throw
// std::bad_alloc to its caller, never terminate the program inside a
// parallel region, and leave the best path as it was after the rounds it
// reports done: equal, pose for pose, to a run asked for that many rounds
// (rebase allocates everything before it changes a particle). That is what
// MappingSession writes out when the refinement runs out of memory.
#include <gtest/gtest.h>

#include <cstdio>
#include <new>
#include <vector>

#include "core/slam_pipeline.h"
#include "failing_new.h"
#include "room_world.h"

namespace rbpf {
namespace {

using test::g_allocations_left;

constexpr int kRounds = 3;

SlamConfig config_for_test(int rounds) {
  SlamConfig c;
  c.particles = 5;
  c.threads = 2;
  c.seed = 7;
  c.refine_rounds = rounds;
  c.linear_update_m = 0.3;
  return c;
}

// The pipeline after every scan of the room run, before finish().
struct Prepared {
  SlamPipeline pipeline;
  explicit Prepared(int rounds) : pipeline(config_for_test(rounds)) {
    for (const LaserScan& s : test::straight_run(30, 0.1)) pipeline.process(s);
  }
};

std::vector<TimedPose> refined(int rounds) {
  Prepared p(rounds);
  p.pipeline.finish();
  return p.pipeline.filter().best_trajectory();
}

void expect_same_path(const std::vector<TimedPose>& a, const std::vector<TimedPose>& b, long k) {
  ASSERT_EQ(a.size(), b.size()) << "k = " << k;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.x, b[i].pose.x) << "k = " << k << ", pose " << i;
    EXPECT_EQ(a[i].pose.y, b[i].pose.y) << "k = " << k << ", pose " << i;
    EXPECT_EQ(a[i].pose.theta, b[i].pose.theta) << "k = " << k << ", pose " << i;
  }
}

TEST(RefinementOutOfMemoryTest, AFailedAllocationKeepsThePathOfTheRoundsDone) {
  std::vector<std::vector<TimedPose>> after_rounds;
  for (int r = 0; r <= kRounds; ++r) after_rounds.push_back(refined(r));
  long total = 0;
  {
    Prepared p(kRounds);
    g_allocations_left = 1000000000L;
    p.pipeline.finish();
    total = 1000000000L - g_allocations_left.exchange(-1);
  }
  ASSERT_GT(total, 100);
  const long step = std::max(1L, total / 30);  // ~30 points across the refinement
  int failures = 0;
  for (long k = 0; k < total; k += step) {
    Prepared p(kRounds);
    g_allocations_left = k;
    bool threw = false;
    try {
      p.pipeline.finish();
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    g_allocations_left = -1;
    const size_t done = p.pipeline.refinement().rounds.size();
    ASSERT_LE(done, static_cast<size_t>(kRounds)) << "k = " << k;
    EXPECT_EQ(threw, done < static_cast<size_t>(kRounds)) << "k = " << k;
    if (threw) ++failures;
    expect_same_path(after_rounds[done], p.pipeline.filter().best_trajectory(), k);
    EXPECT_GT(p.pipeline.filter().best_map().width, 50) << "k = " << k;
  }
  std::printf("%ld allocations in the refinement, %d failed runs\n", total, failures);
  EXPECT_GT(failures, 10);
}

}  // namespace
}  // namespace rbpf
