// The path refinement on the room world (room_world.h): a straight run whose
// nodes sit at their true poses but one, which is displaced by a few
// centimetres and a degree. The displaced node is matched on the map of the
// other fold, built from true poses only: the climb pulls it back to its true
// pose. The other nodes, at their true poses, stay within the climb's finest
// steps: on a map without their own endpoints the cell means are those of the
// other scans' beams, which hit the walls elsewhere in the cells (and for one
// fold, the displaced node's endpoints are mixed in).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/backend/path_refinement.h"
#include "core/map/scan_points.h"
#include "core/slam_pipeline.h"
#include "room_world.h"

namespace rbpf {
namespace {

struct RoomPath {
  SlamConfig config;
  std::vector<LaserScan> scans;
  std::vector<std::shared_ptr<const TrajectoryNode>> nodes;

  // Node `displaced` (if any) is placed at its true pose moved by `offset`.
  explicit RoomPath(int displaced = -1, Pose2 offset = {}, int size = 8) : scans(test::straight_run(size, 0.4)) {
    std::shared_ptr<const TrajectoryNode> parent;
    for (size_t u = 0; u < scans.size(); ++u) {
      const Pose2 truth = scans[u].odometry;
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
  const std::vector<Pose2> poses = refine_path_once(room.path(), room.config, room.config, room.config, 1, &round);
  ASSERT_EQ(room.scans.size(), poses.size());
  for (size_t u = 0; u < poses.size(); ++u) {
    const Pose2& truth = room.scans[u].odometry;
    const double off_m = std::hypot(poses[u].x - truth.x, poses[u].y - truth.y);
    const double turn_rad = std::fabs(normalize_angle(poses[u].theta - truth.theta));
    std::printf("node %zu: %.5f m, %.5f rad from the truth\n", u, off_m, turn_rad);
    // The climb's finest step is 0.05 / 2^5 = 1.6 mm (and as many mrad).
    // Node 3 comes back within two of them. On a map that also held its own
    // displaced endpoints (1 scan in 8) it stayed where it was, 36 mm off:
    // its own cell means make a local optimum the climb does not leave.
    EXPECT_LT(off_m, u == 3 ? 0.0032 : 0.004) << "node " << u;
    EXPECT_LT(turn_rad, 0.002) << "node " << u;
  }
  EXPECT_NEAR(std::hypot(offset.x, offset.y), round.max_move_m, 0.004);
}

TEST(PathRefinementTest, GivesTheSamePosesForAnyThreadCount) {
  const RoomPath room(5, {-0.04, 0.03, -0.02});
  const std::vector<Pose2> one = refine_path_once(room.path(), room.config, room.config, room.config, 1, nullptr);
  const std::vector<Pose2> three = refine_path_once(room.path(), room.config, room.config, room.config, 3, nullptr);
  ASSERT_EQ(one.size(), three.size());
  for (size_t u = 0; u < one.size(); ++u) {
    EXPECT_EQ(one[u].x, three[u].x) << "node " << u;
    EXPECT_EQ(one[u].y, three[u].y) << "node " << u;
    EXPECT_EQ(one[u].theta, three[u].theta) << "node " << u;
  }
}

TEST(PathRefinementTest, AnEmptyPathHasNoPosesAndNoRound) {
  const RoomPath room;
  RefinementRound round;
  round.mean_move_m = 1.0;
  EXPECT_TRUE(refine_path_once({}, room.config, room.config, room.config, 2, &round).empty());
  EXPECT_EQ(1.0, round.mean_move_m);  // untouched
}

// Paths of odd and even sizes: every node of both folds gets its pose (none
// is left out or left at the origin, 3 m from the run's start at (-3, -1)).
// Each climb starts at the truth; on the other fold's map of one to four
// scans 0.4-0.8 m away the cell means are those of other beams, and a climb
// may end up to ~2 cm off (17 mm measured at size 3). A single node's other
// fold is empty: no match, its pose kept exactly.
TEST(PathRefinementTest, EveryNodeOfAPathOfAnySizeGetsItsPose) {
  for (int size : {1, 2, 3, 7}) {
    const RoomPath room(-1, {}, size);
    const std::vector<Pose2> poses = refine_path_once(room.path(), room.config, room.config, room.config, 2, nullptr);
    ASSERT_EQ(static_cast<size_t>(size), poses.size());
    for (size_t u = 0; u < poses.size(); ++u) {
      const Pose2& truth = room.scans[u].odometry;
      const double tol_m = size == 1 ? 0.0 : 0.025;
      EXPECT_NEAR(truth.x, poses[u].x, tol_m) << "size " << size << ", node " << u;
      EXPECT_NEAR(truth.y, poses[u].y, tol_m) << "size " << size << ", node " << u;
      EXPECT_NEAR(truth.theta, poses[u].theta, size == 1 ? 0.0 : 0.02) << "size " << size << ", node " << u;
    }
  }
}

// SlamPipeline::finish runs refine_rounds rounds once, each ending in a rebase;
// with 0 rounds the path is the filter's.
// 40 scans 0.1 m apart, an update every 0.3 m: 13 updates, 6-7 per fold.
// (With 20 scans, 3-4 per fold, the folds' maps are too thin for it: measured
// 0.0057 m from the truth unrefined, 0.0065 refined; 40 scans: 0.0046, 0.0041.)
constexpr int kRoomScans = 40;
std::vector<TimedPose> run_room(int rounds, int finish_calls, RefinementStats* stats) {
  SlamConfig c;
  c.particles = 5;
  c.threads = 1;
  c.refine_rounds = rounds;
  c.linear_update_m = 0.3;
  SlamPipeline pipeline(c);
  for (const LaserScan& s : test::straight_run(kRoomScans, 0.1)) pipeline.process(s);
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
  const std::vector<LaserScan> truth = test::straight_run(kRoomScans, 0.1);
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
