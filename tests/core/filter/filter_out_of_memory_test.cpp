// ParticleFilter when memory runs out. With failing_new.h's operator new
// (std::bad_alloc at the k-th allocation from now, on whichever thread makes
// it), for every k across one update (whose scan matching and map copies run
// on two threads), process() must throw std::bad_alloc to its caller, never
// terminate the program inside a parallel region, and leave a filter that can
// still be read.
#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <stdexcept>
#include <vector>

#include "core/filter/particle_filter.h"
#include "core/slam_config.h"
#include "failing_new.h"
#include "room_world.h"

namespace rbpf {
namespace {

using test::g_allocations_left;
using test::straight_run;

SlamConfig config_for_test() {
  SlamConfig c;
  c.particles = 64;  // >= 64: the map copies of resampling and the map update run in parallel too
  c.threads = 2;
  c.seed = 3;
  c.max_range_m = 20.0;
  c.usable_range_m = 20.0;
  c.linear_update_m = 0.99;  // an update every 5th scan of straight_run
  c.resample_threshold = 1.0;  // resample at every update (Neff < N almost always)
  return c;
}

// Feeds scans[0..9] (two updates) and returns the filter, ready for scan 10,
// the third update.
struct Prepared {
  ParticleFilter filter{config_for_test()};
  std::vector<LaserScan> scans = straight_run(16, 0.2, 180);
  Prepared() {
    for (int i = 0; i < 10; ++i) filter.process(scans[static_cast<size_t>(i)]);
  }
};

long allocations_in_an_update() {
  Prepared p;
  g_allocations_left = 1000000000L;
  EXPECT_TRUE(p.filter.process(p.scans[10]));
  const long used = 1000000000L - g_allocations_left.exchange(-1);
  return used;
}

TEST(FilterOutOfMemoryTest, EveryFailedAllocationOfAnUpdateReachesTheCaller) {
  const long total = allocations_in_an_update();
  ASSERT_GT(total, 10);
  const long step = std::max(1L, total / 40);  // ~40 points across the update
  int failures = 0;
  for (long k = 0; k < total; k += step) {
    Prepared p;
    std::vector<double> lineage_before;
    for (const Particle& q : p.filter.particles()) lineage_before.push_back(q.lineage_log_likelihood);
    g_allocations_left = k;
    bool threw = false;
    try {
      p.filter.process(p.scans[10]);
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    g_allocations_left = -1;
    if (!threw) continue;  // the k-th allocation was in code that handles it (none today)
    ++failures;
    EXPECT_TRUE(p.filter.failed()) << "k = " << k;
    // All or nothing: either no particle was weighted by the failed scan, or
    // (the failure came after the weights, in resampling or the map update)
    // every one was; and every particle's path ends at the same update.
    const std::vector<Particle>& after = p.filter.particles();
    if (after.size() == lineage_before.size()) {
      size_t weighted = 0;
      for (size_t i = 0; i < after.size(); ++i)
        weighted += after[i].lineage_log_likelihood != lineage_before[i] ? 1 : 0;
      EXPECT_TRUE(weighted == 0 || weighted == after.size()) << "k = " << k << ": " << weighted;
    }
    for (const Particle& q : after) EXPECT_EQ(after.front().node->update, q.node->update) << "k = " << k;
    EXPECT_THROW(p.filter.process(p.scans[11]), std::logic_error) << "k = " << k;
    // Readable: the best particle's path up to the scan before, and its map.
    p.filter.keep_only_best();
    EXPECT_EQ(1u, p.filter.particles().size());
    const size_t poses = p.filter.best_trajectory().size();
    EXPECT_GE(poses, 10u) << "k = " << k;
    EXPECT_LE(poses, 11u) << "k = " << k;
    const MapImage map = p.filter.best_map();
    EXPECT_GT(map.width, 100) << "k = " << k;
  }
  EXPECT_GT(failures, 0);
}

TEST(FilterOutOfMemoryTest, KeepOnlyBestKeepsTheBestPathAndGoesOn) {
  Prepared p;
  const std::vector<TimedPose> before = p.filter.best_trajectory();
  p.filter.keep_only_best();
  ASSERT_EQ(1u, p.filter.particles().size());
  const std::vector<TimedPose> after = p.filter.best_trajectory();
  ASSERT_EQ(before.size(), after.size());
  for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(before[i].pose.x, after[i].pose.x);
  EXPECT_TRUE(p.filter.process(p.scans[10]));  // not failed: it goes on with one particle
  EXPECT_EQ(1u, p.filter.particles().size());
}

}  // namespace
}  // namespace rbpf
