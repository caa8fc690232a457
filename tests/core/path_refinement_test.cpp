// The path refinement on the room world (room_world.h): a map built from the
// true poses of a straight run, and a path whose nodes sit at those poses but
// one, which is displaced by a few centimetres and a degree. The climb on the
// map pulls the displaced node back to its true pose (the only pose where
// every endpoint lands on its cell mean) and leaves the others where they are.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/path_refinement.h"
#include "core/scan_points.h"
#include "core/slam_pipeline.h"
#include "room_world.h"

namespace rbpf {
namespace {

struct RoomPath {
  SlamConfig config;
  std::vector<LaserScan> scans = test::straight_run(8, 0.4);
  GridMap map{config.delta_m};
  std::vector<std::shared_ptr<const TrajectoryNode>> nodes;

  // Node `displaced` (if any) is placed at its true pose moved by `offset`.
  explicit RoomPath(int displaced = -1, Pose2 offset = {}) {
    std::shared_ptr<const TrajectoryNode> parent;
    for (size_t u = 0; u < scans.size(); ++u) {
      const Pose2 truth = scans[u].odometry;
      const ScanPoints points = make_scan_points(scans[u], config);
      const Pose2 lp = compose(truth, points.laser_offset);
      for (const BeamPoint& b : points.hits)
        map.add_endpoint(lp.x + std::cos(lp.theta) * b.x - std::sin(lp.theta) * b.y,
                         lp.y + std::sin(lp.theta) * b.x + std::cos(lp.theta) * b.y);
      const Pose2 pose = static_cast<int>(u) == displaced
                             ? Pose2{truth.x + offset.x, truth.y + offset.y, truth.theta + offset.theta}
                             : truth;
      parent = std::make_shared<const TrajectoryNode>(pose, static_cast<int>(u),
                                                      std::make_shared<const LaserScan>(scans[u]), parent);
      nodes.push_back(parent);
    }
  }
  std::vector<const TrajectoryNode*> path() const { return lineage(nodes.back().get()); }
};

TEST(PathRefinementTest, PullsADisplacedNodeBackAndLeavesTheOthers) {
  const Pose2 offset{0.03, -0.02, 0.015};  // 3.6 cm and 0.9 degrees
  const RoomPath room(3, offset);
  RefinementRound round;
  const std::vector<Pose2> poses = refine_path_once(room.path(), room.map, room.config, 1, &round);
  ASSERT_EQ(room.scans.size(), poses.size());
  for (size_t u = 0; u < poses.size(); ++u) {
    const Pose2& truth = room.scans[u].odometry;
    const double tol_m = u == 3 ? 0.004 : 1e-9;  // the climb's finest step is 0.05 / 2^5 = 1.6 mm
    EXPECT_NEAR(truth.x, poses[u].x, tol_m) << "node " << u;
    EXPECT_NEAR(truth.y, poses[u].y, tol_m) << "node " << u;
    EXPECT_NEAR(truth.theta, poses[u].theta, u == 3 ? 0.002 : 1e-9) << "node " << u;
  }
  // One node of eight moved by ~3.6 cm: the mean move is an eighth of it.
  EXPECT_NEAR(std::hypot(offset.x, offset.y) / 8.0, round.mean_move_m, 0.001);
  EXPECT_NEAR(std::hypot(offset.x, offset.y), round.max_move_m, 0.004);
  EXPECT_NEAR(offset.theta / 8.0, round.mean_turn_rad, 0.0005);
}

TEST(PathRefinementTest, GivesTheSamePosesForAnyThreadCount) {
  const RoomPath room(5, {-0.04, 0.03, -0.02});
  const std::vector<Pose2> one = refine_path_once(room.path(), room.map, room.config, 1, nullptr);
  const std::vector<Pose2> three = refine_path_once(room.path(), room.map, room.config, 3, nullptr);
  ASSERT_EQ(one.size(), three.size());
  for (size_t u = 0; u < one.size(); ++u) {
    EXPECT_EQ(one[u].x, three[u].x) << "node " << u;
    EXPECT_EQ(one[u].y, three[u].y) << "node " << u;
    EXPECT_EQ(one[u].theta, three[u].theta) << "node " << u;
  }
}

TEST(PathRefinementTest, AnEmptyPathHasNoPoses) {
  const RoomPath room;
  RefinementRound round;
  round.mean_move_m = 1.0;
  EXPECT_TRUE(refine_path_once({}, room.map, room.config, 2, &round).empty());
}

// SlamPipeline::finish runs refine_rounds rounds once, each ending in a rebase;
// with 0 rounds the path is the filter's.
std::vector<TimedPose> run_room(int rounds, int finish_calls, RefinementStats* stats) {
  SlamConfig c;
  c.particles = 5;
  c.threads = 1;
  c.refine_rounds = rounds;
  c.linear_update_m = 0.3;
  SlamPipeline pipeline(c);
  for (const LaserScan& s : test::straight_run(20, 0.1)) pipeline.process(s);
  for (int k = 0; k < finish_calls; ++k) pipeline.finish();
  if (stats) *stats = pipeline.refinement();
  EXPECT_EQ(static_cast<size_t>(finish_calls > 0 ? rounds : 0), pipeline.filter().stats().rebases);
  return pipeline.filter().best_trajectory();
}

TEST(PathRefinementTest, ThePipelineRefinesOnceAtTheEnd) {
  RefinementStats stats;
  const std::vector<TimedPose> unrefined = run_room(3, 0, nullptr);
  EXPECT_EQ(unrefined.size(), run_room(0, 1, nullptr).size());
  const std::vector<TimedPose> refined = run_room(3, 2, &stats);  // the second call does nothing
  EXPECT_EQ(3u, stats.rounds.size());
  ASSERT_EQ(unrefined.size(), refined.size());
  // Perfect odometry and scans: the filter's poses carry only its motion
  // noise, which the refinement takes out; the refined path is no farther
  // from the truth than the filter's.
  const std::vector<LaserScan> truth = test::straight_run(20, 0.1);
  double before = 0.0, after = 0.0;
  for (size_t k = 0; k < refined.size(); ++k) {
    before += std::hypot(unrefined[k].pose.x - truth[k].odometry.x, unrefined[k].pose.y - truth[k].odometry.y);
    after += std::hypot(refined[k].pose.x - truth[k].odometry.x, refined[k].pose.y - truth[k].odometry.y);
  }
  std::printf("room: mean distance to the truth %.5f m unrefined, %.5f m refined\n", before / refined.size(),
              after / refined.size());
  EXPECT_LE(after, before + 1e-9);
}

}  // namespace
}  // namespace rbpf
