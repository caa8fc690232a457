// interpolate_path on a hand-built lineage of three updates whose corrected
// poses differ from their odometry, so that the forward and the backward
// placements of a scan between updates differ and their blend can be worked
// out by hand:
//   update 0: t = 0, odometry (0, 0, 0), pose (0, 0, 0)
//   update 1: t = 1, odometry (1, 0, 0), pose (1.2, 0, 0)
//   update 2: t = 2, odometry (2, 0, 0), pose (2.2, 0, pi/2)
#include "core/trajectory/trajectory_interpolation.h"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

namespace rbpf {
namespace {

struct Lineage {
  std::vector<std::shared_ptr<const TrajectoryNode>> nodes;

  void add(double t, const Pose2& odometry, const Pose2& pose) {
    auto scan = std::make_shared<LaserScan>();
    scan->timestamp_s = t;
    scan->odometry = odometry;
    const int update = static_cast<int>(nodes.size());
    nodes.push_back(std::make_shared<const TrajectoryNode>(pose, update, std::move(scan),
                                                           nodes.empty() ? nullptr : nodes.back()));
  }
  std::vector<const TrajectoryNode*> path() const { return lineage(nodes.back().get()); }
};

Lineage three_updates() {
  Lineage l;
  l.add(0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  l.add(1.0, {1.0, 0.0, 0.0}, {1.2, 0.0, 0.0});
  l.add(2.0, {2.0, 0.0, 0.0}, {2.2, 0.0, kPi / 2});
  return l;
}

void expect_pose(const TimedPose& p, double t, double x, double y, double theta) {
  EXPECT_DOUBLE_EQ(p.timestamp_s, t);
  EXPECT_NEAR(p.pose.x, x, 1e-12);
  EXPECT_NEAR(p.pose.y, y, 1e-12);
  EXPECT_NEAR(p.pose.theta, theta, 1e-12);
}

TEST(TrajectoryInterpolationTest, AScanAtAnUpdateGetsItsPose) {
  const Lineage l = three_updates();
  const std::vector<TimedPose> out =
      interpolate_path(l.path(), {{0.0, {0.0, 0.0, 0.0}, 0}, {1.0, {1.0, 0.0, 0.0}, 1}, {2.0, {2.0, 0.0, 0.0}, 2}});
  ASSERT_EQ(out.size(), 3u);
  expect_pose(out[0], 0.0, 0.0, 0.0, 0.0);
  expect_pose(out[1], 1.0, 1.2, 0.0, 0.0);
  expect_pose(out[2], 2.0, 2.2, 0.0, kPi / 2);
}

TEST(TrajectoryInterpolationTest, BetweenUpdatesTheTwoPlacementsAreBlendedByTime) {
  const Lineage l = three_updates();
  const std::vector<TimedPose> out = interpolate_path(
      l.path(), {{0.5, {0.5, 0.0, 0.0}, 0}, {0.25, {0.25, 0.0, 0.0}, 0}, {1.5, {1.5, 0.0, 0.0}, 1}});
  ASSERT_EQ(out.size(), 3u);
  // Forward from update 0: (0.5, 0); backward from update 1: 1.2 - 0.5 = 0.7.
  // Half way: 0.6.
  expect_pose(out[0], 0.5, 0.6, 0.0, 0.0);
  // A quarter of the way: forward 0.25, backward 1.2 - 0.75 = 0.45; 0.25 + 0.25 * 0.2.
  expect_pose(out[1], 0.25, 0.3, 0.0, 0.0);
  // Forward from update 1: (1.2 + 0.5, 0, 0) = (1.7, 0, 0). Backward from
  // update 2: (2.2, 0, pi/2) composed with (-0.5, 0, 0) = (2.2, -0.5, pi/2).
  // Half way: (1.95, -0.25, pi/4).
  expect_pose(out[2], 1.5, 1.95, -0.25, kPi / 4);
}

TEST(TrajectoryInterpolationTest, AfterTheLastUpdateOnlyTheForwardPlacement) {
  const Lineage l = three_updates();
  // (2.2, 0, pi/2) composed with (0.5, 0, 0): half a metre along +y.
  const std::vector<TimedPose> out = interpolate_path(l.path(), {{3.0, {2.5, 0.0, 0.0}, 2}});
  ASSERT_EQ(out.size(), 1u);
  expect_pose(out[0], 3.0, 2.2, 0.5, kPi / 2);
}

TEST(TrajectoryInterpolationTest, OutsideTheUpdatesTimesTheBlendIsClamped) {
  const Lineage l = three_updates();
  // Stamped before update 0 (jitter): the blend stays at update 0's side,
  // the forward placement (-0.5, 0, 0); stamped after update 1 while still
  // recorded under update 0: update 1's side, 1.2 + (0.9 - 1) = 1.1.
  const std::vector<TimedPose> out =
      interpolate_path(l.path(), {{-0.5, {-0.5, 0.0, 0.0}, 0}, {1.5, {0.9, 0.0, 0.0}, 0}});
  ASSERT_EQ(out.size(), 2u);
  expect_pose(out[0], -0.5, -0.5, 0.0, 0.0);
  expect_pose(out[1], 1.5, 1.1, 0.0, 0.0);
}

TEST(TrajectoryInterpolationTest, HeadingsBlendAlongTheShorterArc) {
  Lineage l;
  l.add(0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 2.9});
  l.add(1.0, {0.0, 0.0, 0.0}, {0.0, 0.0, -3.0});
  // From 2.9 to -3.0 the shorter way is +(2 pi - 5.9) through pi; half of it:
  // 2.9 + pi - 2.95 = pi - 0.05.
  const std::vector<TimedPose> out = interpolate_path(l.path(), {{0.5, {0.0, 0.0, 0.0}, 0}});
  ASSERT_EQ(out.size(), 1u);
  expect_pose(out[0], 0.5, 0.0, 0.0, kPi - 0.05);
}

TEST(TrajectoryInterpolationTest, UpdatesAtOneTimeTakeTheForwardPlacement) {
  Lineage l;
  l.add(1.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  l.add(1.0, {1.0, 0.0, 0.0}, {1.5, 0.0, 0.0});
  // No time between the updates to blend over: forward from update 0, 0.5.
  const std::vector<TimedPose> out = interpolate_path(l.path(), {{1.0, {0.5, 0.0, 0.0}, 0}});
  ASSERT_EQ(out.size(), 1u);
  expect_pose(out[0], 1.0, 0.5, 0.0, 0.0);
}

}  // namespace
}  // namespace rbpf
