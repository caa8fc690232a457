// ScanPoints / make_rays: the three beam classes (hit, no-return, invalid),
// endpoints and free-check points in the laser frame, lskip thinning, and the
// clipping of no-returns to min(usable_range, max_range, no_return_free_range_m).
#include "core/map/scan_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/common/laser_scan.h"
#include "core/common/pose.h"
#include "core/slam_config.h"

namespace rbpf {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

SlamConfig sensor_config(double max_m, double usable_m, double min_m = 0.0) {
  SlamConfig c;
  c.max_range_m = max_m;
  c.usable_range_m = usable_m;
  c.min_range_m = min_m;
  c.delta_m = 0.05;
  return c;
}

LaserScan scan_of(std::vector<float> ranges, double start = 0.0, double increment = 0.01) {
  LaserScan s;
  s.start_angle_rad = start;
  s.angle_increment_rad = increment;
  s.ranges_m = std::move(ranges);
  return s;
}

TEST(ScanPointsTest, Classification) {
  // max 10 m, usable 5 m, min 0.
  const SlamConfig c = sensor_config(10.0, 5.0);
  const LaserScan s = scan_of({
      kNaN,    // invalid
      kInf,    // no-return
      -kInf,   // invalid
      -1.0f,   // invalid: negative
      0.0f,    // invalid: r <= min_range (0)
      10.0f,   // no-return: r >= max_range
      12.0f,   // no-return: beyond max_range
      6.0f,    // no-return: below max but beyond usable
      2.0f,    // hit
      5.0f,    // hit: r == usable is still usable
      4.99f,   // hit
  });
  const ScanPoints p = make_scan_points(s, c, c);
  EXPECT_EQ(4u, p.invalid);
  EXPECT_EQ(4u, p.no_return);
  ASSERT_EQ(3u, p.hits.size());
  // The hits keep the beam order; beam i is at 0.01 i rad.
  EXPECT_NEAR(2.0 * std::cos(0.08), p.hits[0].x, 1e-6);
  EXPECT_NEAR(5.0 * std::cos(0.09), p.hits[1].x, 1e-6);
  EXPECT_NEAR(4.99 * std::sin(0.10), p.hits[2].y, 1e-6);
  EXPECT_EQ(3u, p.matched.size());  // lskip 0: every hit is matched
}

TEST(ScanPointsTest, MinRangeAndUsableAboveMax) {
  // min 0.5: 0.5 itself is invalid (r <= min), 0.51 is a hit. usable 80 > max
  // 10: the max range decides, so 9.99 is a hit and 10 a no-return.
  const SlamConfig c = sensor_config(10.0, 80.0, 0.5);
  const ScanPoints p = make_scan_points(scan_of({0.3f, 0.5f, 0.51f, 9.99f, 10.0f}), c, c);
  EXPECT_EQ(2u, p.invalid);
  EXPECT_EQ(1u, p.no_return);
  ASSERT_EQ(2u, p.hits.size());
  EXPECT_NEAR(0.51 * std::cos(0.02), p.hits[0].x, 1e-6);
  EXPECT_NEAR(9.99 * std::cos(0.03), p.hits[1].x, 1e-5);
}

TEST(ScanPointsTest, EndpointsAndFreePointsInTheLaserFrame) {
  // Beams at 0, 90, 180 and 270 degrees.
  SlamConfig c = sensor_config(50.0, 50.0);
  LaserScan s = scan_of({1.0f, 2.0f, 3.0f, 4.0f}, 0.0, kPi / 2);
  s.laser_offset = {0.3, -0.1, 0.2};
  const ScanPoints p = make_scan_points(s, c, c);
  ASSERT_EQ(4u, p.hits.size());
  const double back = 0.05 * std::sqrt(2.0);  // the free point is sqrt(2) cells closer
  // Beam at +90 degrees with r = 2 ends at (0, 2), free point at (0, 2 - back).
  EXPECT_NEAR(0.0, p.hits[1].x, 1e-12);
  EXPECT_NEAR(2.0, p.hits[1].y, 1e-12);
  EXPECT_NEAR(0.0, p.hits[1].fx, 1e-12);
  EXPECT_NEAR(2.0 - back, p.hits[1].fy, 1e-12);
  EXPECT_NEAR(1.0, p.hits[0].x, 1e-12);
  EXPECT_NEAR(0.0, p.hits[0].y, 1e-12);
  EXPECT_NEAR(1.0 - back, p.hits[0].fx, 1e-12);
  EXPECT_NEAR(-3.0, p.hits[2].x, 1e-12);
  EXPECT_NEAR(-(3.0 - back), p.hits[2].fx, 1e-12);
  EXPECT_NEAR(-4.0, p.hits[3].y, 1e-12);
  EXPECT_NEAR(-(4.0 - back), p.hits[3].fy, 1e-12);
  // Points stay in the laser frame: the offset is carried, not applied.
  EXPECT_EQ(0.3, p.laser_offset.x);
  EXPECT_EQ(-0.1, p.laser_offset.y);
  EXPECT_EQ(0.2, p.laser_offset.theta);
}

TEST(ScanPointsTest, FreePointOfAVeryShortBeamIsTheLaser) {
  // r = 0.05 < sqrt(2) * delta = 0.0707: the free point is clamped to the origin.
  const SlamConfig c = sensor_config(10.0, 10.0);
  const ScanPoints p = make_scan_points(scan_of({0.05f}), c, c);
  ASSERT_EQ(1u, p.hits.size());
  EXPECT_EQ(0.0, p.hits[0].fx);
  EXPECT_EQ(0.0, p.hits[0].fy);
}

TEST(ScanPointsTest, LskipThinsTheMatchedBeams) {
  std::vector<float> ranges;
  for (int i = 0; i < 10; ++i) ranges.push_back(1.0f + static_cast<float>(i));
  SlamConfig c = sensor_config(50.0, 50.0);
  const LaserScan s = scan_of(ranges, 0.0, 0.0);  // all along +x: x = range
  for (const auto& [lskip, expected] : std::vector<std::pair<int, std::vector<double>>>{
           {0, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
           {1, {1, 3, 5, 7, 9}},
           {2, {1, 4, 7, 10}},  // every 3rd: indices 0, 3, 6, 9
           {4, {1, 6}},
           {9, {1}},
           {50, {1}}}) {
    c.lskip = lskip;
    const ScanPoints p = make_scan_points(s, c, c);
    EXPECT_EQ(10u, p.hits.size()) << "lskip " << lskip;  // all hits are still kept
    std::vector<double> xs;
    for (const BeamPoint& b : p.matched) xs.push_back(b.x);
    EXPECT_EQ(expected, xs) << "lskip " << lskip;
  }
}

TEST(ScanPointsTest, LskipCountsHitsNotRawBeams) {
  // NaNs in between are dropped first; every 2nd of the hits {1, 2, 3} is {1, 3}.
  SlamConfig c = sensor_config(50.0, 50.0);
  c.lskip = 1;
  const ScanPoints p = make_scan_points(scan_of({1.0f, kNaN, 2.0f, kNaN, 3.0f}, 0.0, 0.0), c, c);
  ASSERT_EQ(2u, p.matched.size());
  EXPECT_EQ(1.0, p.matched[0].x);
  EXPECT_EQ(3.0, p.matched[1].x);
}

TEST(ScanPointsTest, RaysClipNoReturnsToTheUsableRange) {
  const LaserScan s = scan_of({kNaN, kInf, 10.0f, 6.0f, 2.0f, -1.0f, 5.0f}, 1.0, 0.5);
  // usable 5 < max 10: no-returns become 5 m free rays; invalid beams vanish.
  const std::vector<Ray> rays = make_rays(s, sensor_config(10.0, 5.0));
  ASSERT_EQ(5u, rays.size());
  const double angles[] = {1.5, 2.0, 2.5, 3.0, 4.0};  // beams 1, 2, 3, 4, 6
  const double ranges[] = {5.0, 5.0, 5.0, 2.0, 5.0};
  const bool hits[] = {false, false, false, true, true};
  for (size_t i = 0; i < rays.size(); ++i) {
    EXPECT_DOUBLE_EQ(angles[i], rays[i].angle_rad) << i;
    EXPECT_DOUBLE_EQ(ranges[i], rays[i].range_m) << i;
    EXPECT_EQ(hits[i], rays[i].hit) << i;
  }
  // usable 80 > max 10: no-returns are clipped to the max range instead
  // (no_return_free_range_m above it).
  SlamConfig wide = sensor_config(10.0, 80.0);
  wide.no_return_free_range_m = 100.0;
  const std::vector<Ray> far = make_rays(s, wide);
  ASSERT_EQ(5u, far.size());
  EXPECT_DOUBLE_EQ(10.0, far[0].range_m);
  EXPECT_FALSE(far[0].hit);
  EXPECT_DOUBLE_EQ(10.0, far[1].range_m);
  EXPECT_DOUBLE_EQ(6.0, far[2].range_m);  // 6 < 10 is a hit now
  EXPECT_TRUE(far[2].hit);
}

TEST(ScanPointsTest, NoReturnsClearFreeSpaceOnlyUpToTheirOwnRange) {
  // max 10, usable 8: +inf and 10 are no-returns, 9 is a return beyond the
  // usable range (free up to 8 m whatever no_return_free_range_m says), 2 a hit.
  const LaserScan s = scan_of({kInf, 10.0f, 9.0f, 2.0f}, 0.0, 0.5);
  SlamConfig c = sensor_config(10.0, 8.0);
  c.no_return_free_range_m = 3.0;
  const std::vector<Ray> rays = make_rays(s, c);
  ASSERT_EQ(4u, rays.size());
  const double ranges[] = {3.0, 3.0, 8.0, 2.0};
  for (size_t i = 0; i < rays.size(); ++i) EXPECT_DOUBLE_EQ(ranges[i], rays[i].range_m) << i;
  c.no_return_free_range_m = 20.0;  // above the usable range: the usable range
  EXPECT_DOUBLE_EQ(8.0, make_rays(s, c)[0].range_m);
  c.no_return_free_range_m = 0.0;  // never: the no-returns leave no ray
  const std::vector<Ray> none = make_rays(s, c);
  ASSERT_EQ(2u, none.size());
  EXPECT_DOUBLE_EQ(8.0, none[0].range_m);
  EXPECT_FALSE(none[0].hit);
  EXPECT_TRUE(none[1].hit);
  // The particle maps are not concerned: the same hits either way.
  EXPECT_EQ(1u, make_scan_points(s, c, c).hits.size());
  EXPECT_EQ(3u, make_scan_points(s, c, c).no_return);
}

}  // namespace
TEST(ScanPointsTest, LaserFrameCarriesAPointIntoThePosesFrame) {
  // A laser at (1, 2) facing +y: its point (1, 0.5) lies 1 m ahead, 0.5 m to
  // its left, i.e. at (1 - 0.5, 2 + 1) = (0.5, 3).
  const LaserFrame laser({1.0, 2.0, kPi / 2});
  const BeamPoint b{1.0, 0.5, 0.0, 0.0};
  EXPECT_NEAR(0.5, laser.endpoint_x(b), 1e-15);
  EXPECT_NEAR(3.0, laser.endpoint_y(b), 1e-15);
  const LaserFrame identity(Pose2{});
  EXPECT_EQ(1.0, identity.endpoint_x(b));
  EXPECT_EQ(0.5, identity.endpoint_y(b));
}

}  // namespace rbpf
