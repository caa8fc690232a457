// The filter's documented behaviour on input that is wrong or extreme: each
// case has a defined result, never a crash (see ParticleFilter::process).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/filter/particle_filter.h"
#include "core/slam_config.h"
#include "room_world.h"

namespace rbpf {
namespace {

using test::room_scan;
using test::straight_run;

SlamConfig config() {
  SlamConfig c;
  c.particles = 6;
  c.threads = 1;
  c.seed = 3;
  c.max_range_m = 20.0;
  c.linear_update_m = 0.99;
  return c;
}

TEST(FilterLimitsTest, ScanOlderThanThePreviousIsCountedAndUsed) {
  // Real logs have timestamp jitter; the scan is still data.
  ParticleFilter f(config());
  std::vector<LaserScan> scans = straight_run(6);
  scans[3].timestamp_s = scans[1].timestamp_s - 1.0;  // time goes backwards
  for (const LaserScan& s : scans) f.process(s);
  EXPECT_EQ(1u, f.stats().time_backwards);
  EXPECT_EQ(6u, f.stats().scans);
  const auto t = f.best_trajectory();
  ASSERT_EQ(6u, t.size());
  EXPECT_EQ(scans[3].timestamp_s, t[3].timestamp_s);  // in arrival order, its own time
  EXPECT_NEAR(scans[3].odometry.x, t[3].pose.x, 0.05);
}

TEST(FilterLimitsTest, NonFiniteTimeOrOdometryIsDroppedAndCounted) {
  ParticleFilter f(config());
  std::vector<LaserScan> scans = straight_run(5);
  scans[1].odometry.x = std::numeric_limits<double>::quiet_NaN();
  scans[2].timestamp_s = std::numeric_limits<double>::infinity();
  scans[3].angle_increment_rad = std::numeric_limits<double>::quiet_NaN();
  for (const LaserScan& s : scans) f.process(s);
  EXPECT_EQ(3u, f.stats().rejected_invalid);
  EXPECT_EQ(2u, f.best_trajectory().size());
}

// Values a corrupt record or a bad LCM message can carry: mapped, a laser
// 1e5 m from the robot allocated gigabytes of map index and a pose beyond
// 2^31 cells overflowed the cell index. scan_input_problem() rejects them.
TEST(FilterLimitsTest, ScansBeyondTheInputLimitsAreDroppedAndCounted) {
  ParticleFilter f(config());
  std::vector<LaserScan> scans = straight_run(7);
  scans[1].laser_offset.x = 1e5;
  scans[2].odometry.y = 1.1e8;
  scans[3].angle_increment_rad = 0.0;
  scans[4].start_angle_rad = 1e30;
  scans[5].angle_increment_rad = 1.0;  // 360 beams a radian apart
  for (const LaserScan& s : scans) f.process(s);
  EXPECT_EQ(5u, f.stats().rejected_invalid);
  EXPECT_EQ(2u, f.best_trajectory().size());
  EXPECT_STREQ("laser is more than 10 m from the robot (laser pose against robot pose: not a mounting offset)",
               scan_input_problem(scans[1]));
  EXPECT_EQ(nullptr, scan_input_problem(scans[0]));
}

TEST(FilterLimitsTest, OdometryJumpIsADiscontinuityNotAMotion) {
  // The odometry is reset by +100 m in x halfway: the robot did not move.
  ParticleFilter f(config());
  std::vector<LaserScan> scans = straight_run(16);
  for (size_t k = 8; k < scans.size(); ++k) scans[k].odometry.x += 100.0;
  for (const LaserScan& s : scans) f.process(s);
  EXPECT_EQ(1u, f.stats().odometry_jumps);
  const auto t = f.best_trajectory();
  ASSERT_EQ(16u, t.size());
  for (size_t i = 1; i < t.size(); ++i)  // no jump in the path: steps of ~0.2 m or less
    EXPECT_LT(std::hypot(t[i].pose.x - t[i - 1].pose.x, t[i].pose.y - t[i - 1].pose.y), 0.35)
        << i;
}

TEST(FilterLimitsTest, HugeScanOfAHundredThousandBeams) {
  ParticleFilter f(config());
  for (int k = 0; k < 6; ++k) f.process(room_scan({-3.0 + 0.2 * k, -1.0, 0.0}, 10.0 + k, 100000));
  EXPECT_EQ(2u, f.stats().updates);  // the first scan and one at 1 m
  const MapImage m = f.best_map();
  EXPECT_GT(std::count(m.cells.begin(), m.cells.end(), int8_t{100}), 500);
}

TEST(FilterLimitsTest, ScanOfOnlyInvalidReadingsKeepsThePrior) {
  ParticleFilter f(config());
  for (int k = 0; k < 11; ++k) {
    LaserScan s = room_scan({-3.0 + 0.2 * k, -1.0, 0.0}, 10.0 + k);
    for (size_t i = 0; i < s.ranges_m.size(); ++i)
      s.ranges_m[i] = (i % 2) ? std::numeric_limits<float>::quiet_NaN() : -1.0f;
    f.process(s);
  }
  EXPECT_EQ(3u, f.stats().updates);
  EXPECT_EQ(2u * 6u, f.stats().unmatched);  // every particle at both later updates
  EXPECT_EQ(0u, f.stats().beams_hit);
  EXPECT_EQ(11u, f.best_trajectory().size());
  const MapImage m = f.best_map();  // nothing seen: no occupied cell
  EXPECT_EQ(0, std::count(m.cells.begin(), m.cells.end(), int8_t{100}));
}

// The improved proposal has no mode to sample around where the match failed:
// the particles keep their motion samples and weights, as without it.
TEST(FilterLimitsTest, ScanOfOnlyInvalidReadingsKeepsThePriorWithTheImprovedProposal) {
  SlamConfig improved = config();
  improved.improved_proposal = true;
  ParticleFilter plain_filter(config()), improved_filter(improved);
  for (int k = 0; k < 11; ++k) {
    LaserScan s = room_scan({-3.0 + 0.2 * k, -1.0, 0.0}, 10.0 + k);
    if (k > 0) std::fill(s.ranges_m.begin(), s.ranges_m.end(), std::numeric_limits<float>::quiet_NaN());
    plain_filter.process(s);
    improved_filter.process(s);
  }
  EXPECT_EQ(3u, improved_filter.stats().updates);
  EXPECT_EQ(360u, improved_filter.stats().beams_hit);  // the first scan's, no other
  EXPECT_EQ(2u * 6u, improved_filter.stats().unmatched);
  ASSERT_EQ(plain_filter.particles().size(), improved_filter.particles().size());
  for (size_t i = 0; i < plain_filter.particles().size(); ++i) {
    const Pose2& a = plain_filter.particles()[i].pose;
    const Pose2& b = improved_filter.particles()[i].pose;
    EXPECT_EQ(a.x, b.x) << i;
    EXPECT_EQ(a.y, b.y) << i;
    EXPECT_EQ(a.theta, b.theta) << i;
  }
  EXPECT_EQ(plain_filter.weights(), improved_filter.weights());
}

TEST(FilterLimitsTest, NoScanAtAllGivesAnEmptyResult) {
  ParticleFilter f(config());
  EXPECT_TRUE(f.best_trajectory().empty());
  const MapImage m = f.best_map();
  EXPECT_EQ(0, m.width);
  EXPECT_TRUE(m.cells.empty());
}

}  // namespace
}  // namespace rbpf
