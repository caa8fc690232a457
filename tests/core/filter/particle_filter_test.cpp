// ParticleFilter on a synthetic world: a 10 m x 10 m square room (walls at
// x = ±5 and y = ±5), ray cast analytically, with perfect odometry. Checks the
// initialisation, the update policy (linear, angular, temporal thresholds),
// the trajectory's shape, noise-free tracking, thread-count independence,
// seeds, and the memory accounting of shared tiles.
#include "core/filter/particle_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <set>
#include <vector>

#include "core/map/grid_map.h"
#include "core/common/laser_scan.h"
#include "core/common/pose.h"
#include "core/slam_config.h"
#include "room_world.h"

namespace rbpf {
namespace {

using test::room_range;
using test::room_scan;
using test::straight_run;

SlamConfig small_config() {
  SlamConfig c;
  c.particles = 8;
  c.threads = 1;
  c.seed = 7;
  c.max_range_m = 20.0;
  c.usable_range_m = 20.0;
  // 0.2 m steps: 5 of them are 1.0 m up to rounding, 4 are 0.8 m. A threshold
  // of 0.99 makes "every 5th scan" independent of how 5 x 0.2 rounds.
  c.linear_update_m = 0.99;
  return c;
}

std::set<const GridMap::Tile*> tiles_of(const GridMap& m) {
  std::set<const GridMap::Tile*> s;
  m.for_each_tile([&](const GridMap::Tile* t) { s.insert(t); });
  return s;
}

// The scans (by index) at which process() reported an update.
std::vector<int> update_indices(ParticleFilter& f, const std::vector<LaserScan>& scans) {
  std::vector<int> out;
  for (size_t i = 0; i < scans.size(); ++i)
    if (f.process(scans[i])) out.push_back(static_cast<int>(i));
  return out;
}

TEST(ParticleFilterTest, FirstScanInitialises) {
  SlamConfig c = small_config();
  ParticleFilter f(c);
  const LaserScan first = room_scan({-3.0, -1.0, 0.3}, 10.0);
  EXPECT_TRUE(f.process(first));
  EXPECT_EQ(1u, f.stats().scans);
  EXPECT_EQ(1u, f.stats().updates);
  EXPECT_EQ(0u, f.stats().resamplings);
  ASSERT_EQ(8u, f.particles().size());
  // The map frame is the odometry frame at the first scan.
  const std::set<const GridMap::Tile*> tiles0 = tiles_of(f.particles()[0].map);
  EXPECT_FALSE(tiles0.empty());
  for (const Particle& p : f.particles()) {
    EXPECT_EQ(first.odometry.x, p.pose.x);
    EXPECT_EQ(first.odometry.y, p.pose.y);
    EXPECT_EQ(first.odometry.theta, p.pose.theta);
    // Every particle shares the first particle's tiles: the same objects.
    EXPECT_EQ(tiles0, tiles_of(p.map));
  }
  const std::vector<TimedPose> t = f.best_trajectory();
  ASSERT_EQ(1u, t.size());
  EXPECT_EQ(10.0, t[0].timestamp_s);
  EXPECT_NEAR(-3.0, t[0].pose.x, 1e-12);
  EXPECT_NEAR(-1.0, t[0].pose.y, 1e-12);
  EXPECT_NEAR(0.3, t[0].pose.theta, 1e-12);
}

TEST(ParticleFilterTest, MemoryCountsUniqueTiles) {
  SlamConfig c = small_config();
  c.resample_threshold = 0.0;  // never resample: every particle keeps its lineage
  ParticleFilter f(c);
  const std::vector<LaserScan> scans = straight_run(6);
  f.process(scans[0]);
  // After initialisation all 8 maps are one map: unique tiles = that map's tiles.
  const FilterMemory m0 = f.memory();
  EXPECT_EQ(f.particles()[0].map.tile_count(), m0.unique_tiles);
  EXPECT_GT(m0.unique_tiles, 0u);
  EXPECT_GE(m0.tile_bytes, m0.unique_tiles * GridMap::tile_bytes());
  EXPECT_EQ(1u, m0.trajectory_nodes);  // the root

  for (size_t i = 1; i < scans.size(); ++i) f.process(scans[i]);
  ASSERT_EQ(2u, f.stats().updates);
  // After an update each particle has written its own copy of the tiles the
  // scan touched: the count is the union of the particles' tiles.
  std::set<const GridMap::Tile*> all;
  for (const Particle& p : f.particles()) {
    const auto t = tiles_of(p.map);
    all.insert(t.begin(), t.end());
  }
  const FilterMemory m1 = f.memory();
  EXPECT_EQ(all.size(), m1.unique_tiles);
  EXPECT_GT(m1.unique_tiles, m0.unique_tiles);
  EXPECT_LE(m1.unique_tiles, 8 * f.particles()[0].map.tile_count());
  EXPECT_EQ(1u + 8u, m1.trajectory_nodes);  // the root and one node per particle
  EXPECT_GT(m1.total_bytes(), m1.tile_bytes);
}

TEST(ParticleFilterTest, LinearThreshold) {
  // 0.2 m per scan, threshold 0.99 m: updates at scans 0 (initialisation), 5, 10.
  ParticleFilter f(small_config());
  EXPECT_EQ((std::vector<int>{0, 5, 10}), update_indices(f, straight_run(13)));
  EXPECT_EQ(13u, f.stats().scans);
  EXPECT_EQ(3u, f.stats().updates);
}

TEST(ParticleFilterTest, LinearThresholdIsInclusive) {
  // 0.25 m steps are exact in binary: 4 x 0.25 = 1.0 reaches a 1.0 m threshold.
  SlamConfig c = small_config();
  c.linear_update_m = 1.0;
  ParticleFilter f(c);
  EXPECT_EQ((std::vector<int>{0, 4, 8}), update_indices(f, straight_run(11, 0.25)));
}

TEST(ParticleFilterTest, AngularThreshold) {
  // Turning on the spot by 0.125 rad per scan (exact in binary) with a 0.5 rad
  // threshold: updates at scans 0, 4, 8. The linear threshold is never reached.
  SlamConfig c = small_config();
  c.linear_update_m = 100.0;
  c.angular_update_rad = 0.5;
  std::vector<LaserScan> scans;
  for (int k = 0; k < 10; ++k) scans.push_back(room_scan({0.5, 0.5, 0.125 * k}, 0.1 * k));
  ParticleFilter f(c);
  EXPECT_EQ((std::vector<int>{0, 4, 8}), update_indices(f, scans));
  // Turning back counts too: the angle accumulates |Δθ|.
  SlamConfig c2 = c;
  ParticleFilter g(c2);
  std::vector<LaserScan> wiggle;
  for (int k = 0; k < 9; ++k) wiggle.push_back(room_scan({0.5, 0.5, (k % 2) * 0.125}, 0.1 * k));
  EXPECT_EQ((std::vector<int>{0, 4, 8}), update_indices(g, wiggle));
}

TEST(ParticleFilterTest, TemporalThreshold) {
  // A robot standing still, scans every 0.25 s, temporal_update_s = 1: an update
  // when more than 1 s has passed since the last: at t = 1.25 (scan 5) and
  // t = 2.5 (scan 10); t = 1.0 is not more than 1 s.
  SlamConfig c = small_config();
  c.temporal_update_s = 1.0;
  std::vector<LaserScan> scans;
  for (int k = 0; k < 12; ++k) scans.push_back(room_scan({0.0, 0.0, 0.0}, 0.25 * k));
  ParticleFilter f(c);
  EXPECT_EQ((std::vector<int>{0, 5, 10}), update_indices(f, scans));
  // Off (< 0): standing still never updates after the first scan.
  c.temporal_update_s = -1.0;
  ParticleFilter g(c);
  EXPECT_EQ((std::vector<int>{0}), update_indices(g, scans));
  EXPECT_EQ(1u, g.stats().updates);
  EXPECT_EQ(12u, g.stats().scans);
}

TEST(ParticleFilterTest, ZeroThresholdUpdatesEveryScan) {
  // linear_update_m = 0: "moved at least 0 m" holds for every scan.
  SlamConfig c = small_config();
  c.linear_update_m = 0.0;
  ParticleFilter f(c);
  EXPECT_EQ((std::vector<int>{0, 1, 2, 3}), update_indices(f, straight_run(4)));
}

TEST(ParticleFilterTest, TrajectoryHasOnePosePerScan) {
  ParticleFilter f(small_config());
  const std::vector<LaserScan> scans = straight_run(13);
  for (const LaserScan& s : scans) f.process(s);
  const std::vector<TimedPose> t = f.best_trajectory();
  ASSERT_EQ(scans.size(), t.size());
  for (size_t i = 0; i < scans.size(); ++i) EXPECT_EQ(scans[i].timestamp_s, t[i].timestamp_s) << i;
  // Starts where the odometry starts and stays close to it (default noise,
  // a perfect scan: the matcher pulls every particle back onto the walls).
  EXPECT_NEAR(-3.0, t[0].pose.x, 1e-9);
  for (size_t i = 0; i < scans.size(); ++i) {
    EXPECT_NEAR(scans[i].odometry.x, t[i].pose.x, 0.05) << i;
    EXPECT_NEAR(scans[i].odometry.y, t[i].pose.y, 0.05) << i;
    EXPECT_NEAR(scans[i].odometry.theta, t[i].pose.theta, 0.02) << i;
  }
}

TEST(ParticleFilterTest, NoiseFreeRunFollowsOdometry) {
  // No motion noise and a perfect scan: every particle is the odometry, the
  // matcher has nothing to correct, so the trajectory is the odometry.
  //
  // "Perfect" needs a dense scan (0.25 degree, 1440 beams). With one beam per
  // degree the walls' endpoints are 10-20 cm apart, the new scan's endpoints
  // fall between the old ones, and the endpoint score's maximum sits a few mm
  // off the true pose: the climber then (correctly) moves to it, and the path
  // drifts by ~1 cm over 6 m even with perfect data. At 0.25 degree every
  // wall cell holds an endpoint and the true pose is the score's maximum.
  SlamConfig c = small_config();
  c.srr = c.srt = c.str = c.stt = 0.0;
  ParticleFilter f(c);
  const std::vector<LaserScan> scans = straight_run(31, 0.2, 1440);  // 6 m, 7 updates
  for (const LaserScan& s : scans) f.process(s);
  ASSERT_EQ(7u, f.stats().updates);
  const std::vector<TimedPose> t = f.best_trajectory();
  ASSERT_EQ(scans.size(), t.size());
  for (size_t i = 0; i < scans.size(); ++i) {
    EXPECT_NEAR(scans[i].odometry.x, t[i].pose.x, 1e-3) << i;
    EXPECT_NEAR(scans[i].odometry.y, t[i].pose.y, 1e-3) << i;
    EXPECT_NEAR(scans[i].odometry.theta, t[i].pose.theta, 1e-3) << i;
  }
  // The map shows the walls where they are. The image origin is the corner of
  // its lowest cell, so a world point is at column (x - origin_x) / resolution.
  const MapImage img = f.best_map();
  auto at = [&](double x, double y) {
    return img.at(static_cast<int>(std::floor((x - img.origin_x_m) / img.resolution_m)),
                  static_cast<int>(std::floor((y - img.origin_y_m) / img.resolution_m)));
  };
  EXPECT_EQ(100, at(5.0, -1.0));   // the wall ahead
  EXPECT_EQ(100, at(-5.0, -1.0));  // the wall behind
  EXPECT_EQ(100, at(0.0, 5.0));    // the side walls
  EXPECT_EQ(100, at(0.0, -5.0));
  EXPECT_EQ(0, at(-3.0, -1.0));    // the start, free
  EXPECT_EQ(0, at(2.0, 2.0));      // the room's interior
}

// One run's observable result.
struct RunResult {
  std::vector<TimedPose> trajectory;
  MapImage map;
  size_t resamplings;
};

RunResult run(const SlamConfig& c, int scans) {
  ParticleFilter f(c);
  for (const LaserScan& s : straight_run(scans)) f.process(s);
  return {f.best_trajectory(), f.best_map(), f.stats().resamplings};
}

void expect_same_trajectory(const std::vector<TimedPose>& a, const std::vector<TimedPose>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].timestamp_s, b[i].timestamp_s) << i;
    EXPECT_EQ(a[i].pose.x, b[i].pose.x) << i;  // bit-identical, not just close
    EXPECT_EQ(a[i].pose.y, b[i].pose.y) << i;
    EXPECT_EQ(a[i].pose.theta, b[i].pose.theta) << i;
  }
}

// Runs `c` on `scans` scans at 1 thread and at each of `threads`: the same
// trajectory (bit for bit), map and resamplings every time. Returns the
// 1-thread run.
RunResult expect_same_at_any_thread_count(SlamConfig c, int scans,
                                          std::initializer_list<int> threads) {
  c.threads = 1;
  const RunResult reference = run(c, scans);
  EXPECT_GT(reference.resamplings, 0u);
  for (int t : threads) {
    SCOPED_TRACE(::testing::Message() << t << " threads");
    c.threads = t;
    const RunResult r = run(c, scans);
    expect_same_trajectory(reference.trajectory, r.trajectory);
    EXPECT_EQ(reference.map.width, r.map.width);
    EXPECT_EQ(reference.map.height, r.map.height);
    EXPECT_EQ(reference.map.origin_x_m, r.map.origin_x_m);
    EXPECT_EQ(reference.map.origin_y_m, r.map.origin_y_m);
    EXPECT_TRUE(reference.map.cells == r.map.cells);
    EXPECT_EQ(reference.resamplings, r.resamplings);
  }
  return reference;
}

TEST(ParticleFilterTest, ThreadCountDoesNotChangeTheResult) {
  // Default noise, and resampling whenever Neff < N, so motion sampling,
  // matching, resampling and copy-on-write all run in parallel.
  SlamConfig c = small_config();
  c.particles = 12;
  c.resample_threshold = 1.0;
  expect_same_at_any_thread_count(c, 26, {2, 3, 4, 8});
}

TEST(ParticleFilterTest, ThreadCountDoesNotChangeTheResultWhenMatchingFromOdometryToo) {
  SlamConfig c = small_config();
  c.particles = 12;
  c.resample_threshold = 1.0;
  c.match_from_odometry = true;
  const RunResult reference = expect_same_at_any_thread_count(c, 26, {2, 3, 8});
  // It is a different filter: some particle keeps the odometry's climb.
  c.match_from_odometry = false;
  c.threads = 1;
  const RunResult single = run(c, 26);
  ASSERT_EQ(reference.trajectory.size(), single.trajectory.size());
  EXPECT_NE(reference.trajectory.back().pose.x, single.trajectory.back().pose.x);
}

TEST(ParticleFilterTest, ThreadCountDoesNotChangeTheResultWithManyParticles) {
  // 600 particles: above the sizes where motion sampling, particle copies and
  // map writes also run in parallel (particle_filter.cpp, kParallel*Min).
  SlamConfig c = small_config();
  c.particles = 600;
  c.resample_threshold = 1.0;
  expect_same_at_any_thread_count(c, 11, {2, 3, 8});
}

TEST(ParticleFilterTest, SameSeedSameRunOtherSeedOtherRun) {
  SlamConfig c = small_config();
  const RunResult a = run(c, 16);
  const RunResult b = run(c, 16);
  expect_same_trajectory(a.trajectory, b.trajectory);
  EXPECT_TRUE(a.map.cells == b.map.cells);

  c.seed = 8;
  const RunResult other = run(c, 16);
  ASSERT_EQ(a.trajectory.size(), other.trajectory.size());
  // With noise on, another seed samples other poses: the path differs (the
  // first pose is the first odometry in both).
  EXPECT_EQ(a.trajectory[0].pose.x, other.trajectory[0].pose.x);
  bool differs = false;
  for (size_t i = 1; i < a.trajectory.size(); ++i)
    differs = differs || a.trajectory[i].pose.x != other.trajectory[i].pose.x ||
              a.trajectory[i].pose.y != other.trajectory[i].pose.y ||
              a.trajectory[i].pose.theta != other.trajectory[i].pose.theta;
  EXPECT_TRUE(differs);
}


TEST(ParticleFilterTest, WeightsAreTheNormalisedSmoothedLogWeights) {
  SlamConfig c = small_config();
  c.particles = 5;
  c.ogain = 2.0;
  c.ogain_particles = 0;  // GMapping's: the current count
  ParticleFilter f(c);
  const std::vector<LaserScan> scans = straight_run(13);
  for (size_t i = 0; i < scans.size(); ++i) f.process(scans[i]);
  ASSERT_EQ(5u, f.particles().size());
  EXPECT_DOUBLE_EQ(1.0 / (2.0 * 5.0), f.weight_gain());
  // w_i = exp(g (l_i - max l)) / Σ_j exp(g (l_j - max l)), g = 1 / (ogain N).
  double max_l = -std::numeric_limits<double>::infinity();
  for (const Particle& p : f.particles()) max_l = std::max(max_l, p.log_weight);
  std::vector<double> expected;
  double sum = 0.0;
  for (const Particle& p : f.particles()) sum += expected.emplace_back(std::exp(0.1 * (p.log_weight - max_l)));
  std::set<double> distinct;
  for (const Particle& p : f.particles()) distinct.insert(p.log_weight);
  ASSERT_GT(distinct.size(), 1u) << "the weights must differ for the check to mean something";
  const std::vector<double> w = f.weights();
  ASSERT_EQ(5u, w.size());
  double total = 0.0;
  for (size_t i = 0; i < w.size(); ++i) {
    EXPECT_NEAR(expected[i] / sum, w[i], 1e-15) << i;
    total += w[i];
  }
  EXPECT_NEAR(1.0, total, 1e-15);
}

TEST(ParticleFilterTest, AFixedSmoothingCountMakesTheGainIndependentOfTheParticleCount) {
  // ogain_particles = 4: g = 1 / (2 x 4) with 3 particles and with 9.
  for (const int n : {3, 9}) {
    SlamConfig c = small_config();
    c.particles = n;
    c.ogain = 2.0;
    c.ogain_particles = 4;
    const ParticleFilter f(c);
    EXPECT_DOUBLE_EQ(0.125, f.weight_gain()) << n;
  }
}

TEST(ParticleFilterTest, ResampledChildrenShareTheTilesTheyDidNotChange) {
  // The robot turns in place at the room's centre with a narrow (±0.3 rad)
  // laser, so each update writes only the wall tiles in front of it and the
  // tiles seen before stay as they were.
  SlamConfig c = small_config();
  c.particles = 12;
  c.ogain_particles = 0;       // the weights this sharing bound was worked out with
  c.resample_threshold = 1.0;  // resample at every update
  ParticleFilter f(c);
  for (int k = 0; k < 20; ++k) {
    LaserScan s;
    s.timestamp_s = 10.0 + 0.1 * k;
    s.odometry = {0.0, 0.0, normalize_angle(0.3 * k)};
    s.start_angle_rad = -0.3;
    s.angle_increment_rad = 0.01;
    for (int i = 0; i <= 60; ++i)
      s.ranges_m.push_back(static_cast<float>(
          room_range(0.0, 0.0, s.odometry.theta + s.start_angle_rad + i * s.angle_increment_rad)));
    f.process(s);
  }
  ASSERT_GT(f.stats().resamplings, 0u);
  // Without sharing every particle would own all its tiles.
  size_t owned_if_unshared = 0;
  for (const Particle& p : f.particles()) owned_if_unshared += p.map.tile_count();
  EXPECT_LT(f.memory().unique_tiles, owned_if_unshared / 2);
  // And the count matches a direct de-duplication of the tile pointers.
  std::set<const GridMap::Tile*> unique;
  for (const Particle& p : f.particles()) {
    const auto t = tiles_of(p.map);
    unique.insert(t.begin(), t.end());
  }
  EXPECT_EQ(unique.size(), f.memory().unique_tiles);
}

TEST(ParticleFilterTest, TinyMemoryBudgetCapsTheParticlesAndTheRunFinishes) {
  SlamConfig c = small_config();
  c.particles = 40;
  c.memory_budget_bytes = 1 << 20;  // 1 MiB: far less than 40 particles need here
  ParticleFilter f(c);
  const std::vector<LaserScan> scans = straight_run(26);
  for (const LaserScan& s : scans) f.process(s);
  const FilterStats& st = f.stats();
  ASSERT_FALSE(st.particle_changes.empty());
  EXPECT_EQ(40, st.particle_changes.front().from);
  EXPECT_LT(st.particle_changes.front().to, 40);
  EXPECT_LT(f.particles().size(), 40u);
  EXPECT_GE(f.particles().size(), 1u);
  // Still a full trajectory and a map with walls.
  EXPECT_EQ(scans.size(), f.best_trajectory().size());
  const MapImage map = f.best_map();
  EXPECT_GT(std::count(map.cells.begin(), map.cells.end(), int8_t{100}), 100);
}

// Under a budget each update is planned on the memory held plus what the last
// update added. For the first update that growth is measured from the memory
// after the first scan; measured from nothing, the filter planned for twice
// what it held and cut particles it had room for.
TEST(ParticleFilterTest, FirstUpdateIsPlannedOnItsOwnGrowth) {
  SlamConfig c = small_config();
  c.particles = 40;
  const std::vector<LaserScan> scans = straight_run(26);
  ParticleFilter probe(c);  // no budget: the memory it holds
  size_t k = 0;
  probe.process(scans[k++]);
  const size_t held0 = probe.memory().total_bytes();
  while (!probe.process(scans.at(k++))) {
  }
  const size_t held1 = probe.memory().total_bytes();
  const size_t usable = held1 + (held1 - held0) + held0 / 2;  // room for that growth, not 2 x held1
  ASSERT_GT(held0, 0u);
  ASSERT_LT(usable, 2 * held1);
  c.memory_budget_bytes = (usable + probe.map_reserve_bytes()) / 7 * 10 + 10;

  ParticleFilter f(c);
  int updates = 0;  // process() returns true for the first scan and for each update
  for (size_t i = 0; updates < 3; ++i) updates += f.process(scans.at(i)) ? 1 : 0;
  EXPECT_TRUE(f.stats().particle_changes.empty());  // a cut at the first update applies at the second
  EXPECT_EQ(40u, f.particles().size());
}

// The budget keeps room for writing the best map; that reserve follows the
// grid render_map allocates (the room's 10 m square, 203 x 203 cells with the
// one-cell ring; its 16-cell tiles span 224 x 224), not the block index's
// bounding box (1024 x 1024 cells here, 25 times too much).
TEST(ParticleFilterTest, MapReserveFollowsTheRenderedGrid) {
  SlamConfig c = small_config();
  ParticleFilter f(c);
  for (const LaserScan& s : straight_run(26)) f.process(s);
  const MapImage img = f.best_map();
  const double grid_bytes = 6.0 * img.width * img.height;
  const double reserve = static_cast<double>(f.map_reserve_bytes());
  EXPECT_GE(reserve, grid_bytes);
  EXPECT_LE(reserve, 1.5 * grid_bytes + 10.0 * static_cast<double>(f.memory().trajectory_bytes));
}

// The straight run with the odometry's frame turned by `jump_rad` about the
// pose of scan `at` from that scan on: the odometry reports a turn the robot
// did not make (slip), every later increment right again. Scan `at` is an
// update (linear_update_m: every 5th scan).
std::vector<LaserScan> run_with_heading_jump(int n, int at, double jump_rad) {
  std::vector<LaserScan> scans = straight_run(n);
  const Pose2 pivot = scans[static_cast<size_t>(at)].odometry;
  const Pose2 frame = compose(compose(pivot, Pose2{0.0, 0.0, jump_rad}), inverse(pivot));
  for (size_t k = static_cast<size_t>(at); k < scans.size(); ++k) scans[k].odometry = compose(frame, scans[k].odometry);
  return scans;
}

TEST(ParticleFilterTest, LowScoreUpdatesCountTheBestMatchFarBelowTypicalWithTheGuardOnOrOff) {
  SlamConfig c = small_config();
  c.srr = c.srt = c.str = c.stt = 0.0;  // the jump alone moves the particles off
  {
    ParticleFilter clean(c);
    for (const LaserScan& s : straight_run(26)) clean.process(s);
    EXPECT_EQ(6u, clean.stats().updates);
    EXPECT_EQ(0u, clean.stats().low_score_updates);
    EXPECT_EQ(0u, clean.stats().unmatched);
    EXPECT_EQ(6u * 8u - 8u, clean.stats().particle_updates);  // the first update initialises, matches nothing
  }
  const std::vector<LaserScan> scans = run_with_heading_jump(26, 10, 40.0 * kPi / 180.0);
  c.tracking_guard = false;
  ParticleFilter off(c);
  for (const LaserScan& s : scans) off.process(s);
  EXPECT_GE(off.stats().low_score_updates, 1u);  // the update at the jump; later ones on a bent map may too
  EXPECT_EQ(0u, off.stats().guard_lost);
  c.tracking_guard = true;
  ParticleFilter on(c);
  for (const LaserScan& s : scans) on.process(s);
  EXPECT_EQ(1u, on.stats().guard_lost);
  EXPECT_EQ(0u, on.stats().low_score_updates);  // the guard's pose matched: not low
}

TEST(ParticleFilterTest, NoBudgetNoChanges) {
  SlamConfig c = small_config();
  ParticleFilter f(c);
  for (const LaserScan& s : straight_run(26)) f.process(s);
  EXPECT_TRUE(f.stats().particle_changes.empty());
  EXPECT_EQ(static_cast<size_t>(c.particles), f.particles().size());
}

}  // namespace
}  // namespace rbpf
