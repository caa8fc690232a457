// TrackingGuard on a hand-built room: the map holds its walls, the scan is
// what a 180-degree laser sees from a known pose, matched from predictions up
// to 0.57 m and 50 degrees off (what wheel slip in a fast turn leaves); and the
// rules that decide when it runs and when a particle takes its pose.
#include "core/matching/tracking_guard.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/map/grid_map.h"
#include "core/matching/scan_matcher.h"
#include "core/map/scan_points.h"
#include "core/slam_config.h"
#include "room_world.h"

namespace rbpf {
namespace {

constexpr double kDeg = kPi / 180.0;

// An irregular room, 12 m x 9 m, with a pillar and a recess (no symmetry), its
// walls sampled every 5 cm into the map; the scan sees the points within 10 m
// and ±90 degrees of the robot's heading (a 180-degree laser), occlusion aside.
struct Room {
  SlamConfig config;
  Pose2 truth{6.0, 4.5, 0.3};
  GridMap map{0.05};
  ScanPoints scan;

  void wall(double x0, double y0, double x1, double y1) {
    const int n = static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 0.05);
    for (int i = 0; i <= n; ++i) {
      const double f = static_cast<double>(i) / n, x = x0 + f * (x1 - x0), y = y0 + f * (y1 - y0);
      map.add_endpoint(x, y);
      const Pose2 local = between(truth, {x, y, 0.0});
      if (std::hypot(local.x, local.y) < 10.0 && local.x > 0.0) scan.hits.push_back({local.x, local.y, 0.0, 0.0});
    }
  }
  Room() {
    wall(0, 0, 12, 0), wall(12, 0, 12, 5), wall(12, 5, 10, 5), wall(10, 5, 10, 9), wall(10, 9, 0, 9);
    wall(0, 9, 0, 6), wall(0, 6, -1.5, 6), wall(-1.5, 6, -1.5, 3), wall(-1.5, 3, 0, 3), wall(0, 3, 0, 0);
    wall(4, 3, 5, 3), wall(5, 3, 5, 4), wall(5, 4, 4, 4), wall(4, 4, 4, 3);  // the pillar
    scan.matched = scan.hits;
  }
};

// Predictions at the corners of a ±0.3 m, ±20 degree window, where the climb
// (±0.05 m, ±0.05 rad steps, halved) stops on a poorer optimum (measured: 8%
// and 2% of the score).
TEST(TrackingGuardTest, FindsThePoseFromTheWindowsCornersWhereTheClimbIsLost) {
  const Room room;
  const ScanMatcher matcher(room.config);
  SlamConfig small = room.config;
  small.guard_linear_m = 0.3;
  small.guard_angular_rad = 20.0 * kDeg;
  const TrackingGuard guard(small, small, small);
  for (const Pose2 offset : {Pose2{0.3, 0.3, 15.0 * kDeg}, Pose2{-0.3, -0.3, -20.0 * kDeg}}) {
    const Pose2 prediction{room.truth.x + offset.x, room.truth.y + offset.y, room.truth.theta + offset.theta};
    const MatchResult climb = matcher.match(room.map, prediction, room.scan);
    const MatchResult found = guard.search(matcher, room.map, prediction, room.scan);
    EXPECT_LT(climb.score, 0.2 * found.score);
    EXPECT_NEAR(room.truth.x, found.pose.x, 0.01);
    EXPECT_NEAR(room.truth.y, found.pose.y, 0.01);
    EXPECT_NEAR(0.0, normalize_angle(found.pose.theta - room.truth.theta), 0.2 * kDeg);
    EXPECT_GT(found.score, 0.95 * static_cast<double>(room.scan.matched.size()));
    EXPECT_TRUE(guard.beats(climb.score, found.score));
    EXPECT_TRUE(guard.beats(climb.score, found.score));
  }
}

TEST(TrackingGuardTest, TheDefaultWindowReachesFiftyDegrees) {
  const Room room;
  const ScanMatcher matcher(room.config);
  const TrackingGuard guard(room.config, room.config, room.config);  // ±0.5 m, ±1 rad
  const Pose2 prediction{room.truth.x + 0.4, room.truth.y - 0.4, room.truth.theta + 50.0 * kDeg};
  const MatchResult climb = matcher.match(room.map, prediction, room.scan);
  const MatchResult found = guard.search(matcher, room.map, prediction, room.scan);
  EXPECT_LT(climb.score, 0.5 * found.score);
  EXPECT_NEAR(room.truth.x, found.pose.x, 0.01);
  EXPECT_NEAR(room.truth.y, found.pose.y, 0.01);
  EXPECT_NEAR(0.0, normalize_angle(found.pose.theta - room.truth.theta), 0.2 * kDeg);
}

TEST(TrackingGuardTest, ARightClimbIsNotMoved) {
  const Room room;
  const ScanMatcher matcher(room.config);
  const TrackingGuard guard(room.config, room.config, room.config);
  const Pose2 prediction{room.truth.x + 0.03, room.truth.y, room.truth.theta + 0.02};
  const MatchResult climb = matcher.match(room.map, prediction, room.scan);
  const MatchResult found = guard.search(matcher, room.map, prediction, room.scan);
  EXPECT_NEAR(found.score, climb.score, 0.01 * climb.score);
  EXPECT_FALSE(guard.beats(climb.score, found.score));
}

TEST(TrackingGuardTest, AnEmptyMapIsNoMatch) {
  const Room room;
  const ScanMatcher matcher(room.config);
  const TrackingGuard guard(room.config, room.config, room.config);
  const GridMap empty(0.05);
  const Pose2 prediction{1.0, 2.0, 0.5};
  const MatchResult found = guard.search(matcher, empty, prediction, room.scan);
  EXPECT_EQ(0.0, found.score);
  EXPECT_EQ(prediction.x, found.pose.x);
  EXPECT_EQ(prediction.theta, found.pose.theta);
  EXPECT_FALSE(guard.beats(10.0, found.score));
}

TEST(TrackingGuardTest, DueWhenTheBestClimbFallsFarBelowTheTypicalScore) {
  SlamConfig c;  // guard_score_ratio 0.5, no turn trigger
  TrackingGuard guard(c, c, c);
  EXPECT_FALSE(guard.due(0.0, 10.0));  // nothing typical yet; the turn alone is off
  guard.observe(0.8);
  EXPECT_DOUBLE_EQ(0.8, guard.typical_score_fraction());
  EXPECT_FALSE(guard.due(0.41, 0.0));
  EXPECT_TRUE(guard.due(0.39, 0.0));
  guard.observe(0.0);  // an exponential mean over ~20 updates: one poor scan moves it 5%
  EXPECT_NEAR(0.76, guard.typical_score_fraction(), 1e-12);

  c.guard_turn_rate_rad_s = 1.0;
  const TrackingGuard turning(c, c, c);
  EXPECT_TRUE(turning.due(0.9, 1.0));
  EXPECT_FALSE(turning.due(0.9, 0.99));

  c.tracking_guard = false;
  const TrackingGuard off(c, c, c);
  EXPECT_FALSE(off.due(0.0, 100.0));
  EXPECT_FALSE(off.enabled());
}

TEST(TrackingGuardTest, APoorScanThatTheSearchCannotBeatIsNotALostFilter) {
  SlamConfig c;  // guard_min_gain 0.5
  const TrackingGuard guard(c, c, c);
  EXPECT_FALSE(guard.beats(100.0, 121.0));  // people, glass: the search does little better
  EXPECT_TRUE(guard.beats(100.0, 151.0));
  EXPECT_FALSE(guard.beats(100.0, 149.0));  // a particle whose climb was nearly as good keeps it
  EXPECT_TRUE(guard.beats(0.0, 1.0));
}

TEST(TrackingGuardTest, ScoreFractionIsPerMatchedBeam) {
  ScanPoints p;
  EXPECT_EQ(0.0, TrackingGuard::score_fraction(5.0, p));
  p.matched.resize(4);
  EXPECT_DOUBLE_EQ(0.5, TrackingGuard::score_fraction(2.0, p));
}

}  // namespace
}  // namespace rbpf
