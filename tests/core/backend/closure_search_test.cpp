// ClosureSearch on hand-built worlds: a square loop in a 10 m room whose last
// side the filter believed 0.36 m off (the revisit is found where the scans
// were taken), a corridor driven out and back (ambiguous along its length),
// paths that never come back (no candidates), a score no real match reaches,
// and an evaluation cap.
#include "core/backend/closure_search.h"
#include "core/slam_config.h"

#include <gtest/gtest.h>

#include <cmath>

#include "closure_world.h"

namespace rbpf {
namespace {

// Candidates from 10 m of travel back; the query: the scans of the last 3 m.
SlamConfig config() {
  SlamConfig c;
  c.loop_min_travel_m = 10.0;
  c.loop_query_travel_m = 3.0;
  c.max_range_m = 20.0;
  return c;
}

// The square loop, its nodes from index `from` on believed (dx, dy) off.
test::TestPath drifted_loop(size_t from, double dx, double dy) {
  test::TestPath path(test::square_room(5.0));
  const std::vector<Pose2> truth = test::square_loop();
  for (size_t u = 0; u < truth.size(); ++u)
    path.add(truth[u], u >= from ? test::shifted(truth[u], dx, dy) : truth[u]);
  return path;
}

ClosureCandidate find(const SlamConfig& c, const test::TestPath& path) {
  const std::vector<const TrajectoryNode*> nodes = path.all();
  return ClosureSearch(c, c, c, c).find(nodes, path_travel_m(nodes));
}

TEST(ClosureSearch, PathTravelSumsTheSteps) {
  test::TestPath path(test::square_room(5.0));
  path.add({0, 0, 0});
  path.add({3, 4, 1});  // 5 m
  path.add({3, 4, 2});  // a turn on the spot: 0 m
  path.add({3, 3, 2});  // 1 m
  const std::vector<double> travel = path_travel_m(path.all());
  ASSERT_EQ(4u, travel.size());
  EXPECT_DOUBLE_EQ(0.0, travel[0]);
  EXPECT_DOUBLE_EQ(5.0, travel[1]);
  EXPECT_DOUBLE_EQ(5.0, travel[2]);
  EXPECT_DOUBLE_EQ(6.0, travel[3]);
}

TEST(ClosureSearch, FindsTheRevisitWhereTheScansWereTaken) {
  // The last 13 nodes are believed (0.3, -0.2) off. The current node's scan
  // was taken at (-2, -2) heading -y, where node 0 (heading +x) stood: the
  // match puts the robot there, tied to node 0, measured (0, 0, -90 deg).
  const test::TestPath path = drifted_loop(20, 0.3, -0.2);
  const ClosureCandidate found = find(config(), path);
  ASSERT_EQ(ClosureOutcome::kFound, found.outcome);
  EXPECT_TRUE(found.searched());
  EXPECT_TRUE(found.matched());
  EXPECT_EQ(0, found.anchor);
  EXPECT_NEAR(0.0, found.measured.x, 0.02);
  EXPECT_NEAR(0.0, found.measured.y, 0.02);
  EXPECT_NEAR(-kPi / 2, found.measured.theta, 0.01);
  EXPECT_GE(found.score, config().loop_min_score);
  EXPECT_EQ(0.0, found.second_score);  // a room: no rival
}

TEST(ClosureSearch, IsPure) {
  const test::TestPath path = drifted_loop(20, 0.3, -0.2);
  const std::vector<const TrajectoryNode*> nodes = path.all();
  const std::vector<double> travel = path_travel_m(nodes);
  const SlamConfig cfg = config();
  const ClosureSearch search(cfg, cfg, cfg, cfg);
  const ClosureCandidate a = search.find(nodes, travel);
  const ClosureCandidate b = search.find(nodes, travel);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.anchor, b.anchor);
  EXPECT_EQ(a.measured.x, b.measured.x);
  EXPECT_EQ(a.measured.y, b.measured.y);
  EXPECT_EQ(a.measured.theta, b.measured.theta);
  EXPECT_EQ(a.score, b.score);
}

TEST(ClosureSearch, ACorridorDrivenBackIsAmbiguous) {
  // Out along +x from 0 to 8 m and back, the way back believed 0.3 m ahead.
  // The laser sees 4 m: the current scan (the only one in the query) is two
  // 8 m strips of wall, the reference (nodes 0 to 3, at x = 0 to 1.5 m) two
  // 9.5 m strips; the query fits them as well shifted 1.1 m along x.
  SlamConfig c = config();
  c.max_range_m = 4.0;
  c.loop_query_travel_m = 0.0;
  test::TestPath path(test::corridor(1.0, 100.0));
  for (int k = 0; k <= 16; ++k) path.add({0.5 * k, 0.0, 0.0});
  for (int k = 15; k >= 0; --k) path.add({0.5 * k, 0.0, kPi}, {0.5 * k + 0.3, 0.0, kPi});
  const ClosureCandidate found = find(c, path);
  ASSERT_EQ(ClosureOutcome::kAmbiguous, found.outcome);
  EXPECT_TRUE(found.matched());
  EXPECT_GE(found.score, c.loop_min_score);
  EXPECT_GE(found.second_score, c.loop_uniqueness_ratio * found.score);
}

TEST(ClosureSearch, APathThatHasNotTravelledFarEnoughHasNoCandidates) {
  // 9.5 m of travel in all: no node lies 10 m back.
  test::TestPath path(test::square_room(5.0));
  const std::vector<Pose2> truth = test::square_loop();
  for (size_t u = 0; u < 20; ++u) path.add(truth[u]);
  const ClosureCandidate found = find(config(), path);
  EXPECT_EQ(ClosureOutcome::kNoCandidates, found.outcome);
  EXPECT_FALSE(found.searched());
  EXPECT_FALSE(found.matched());
}

TEST(ClosureSearch, APathThatNeverComesBackHasNoCandidates) {
  // 16 m straight down a corridor: node 0 is 16 m away, beyond the widest window.
  test::TestPath path(test::corridor(1.0, 100.0));
  for (int k = 0; k <= 32; ++k) path.add({0.5 * k, 0.0, 0.0});
  EXPECT_EQ(ClosureOutcome::kNoCandidates, find(config(), path).outcome);
}

TEST(ClosureSearch, TheReferenceIsTheNearestCandidates) {
  // The believed pose (-1.7, -2.2) lies 0.28 m from node 1 (-1.5, -2), 0.36 m
  // from node 0, 0.73 m from node 2 and 1.22 m from node 3 (node 3's window:
  // 1 + 0.03 x 14.5 = 1.435 m; node 4 lies beyond its own). With one
  // reference node, node 1's scan is the reference and node 1 the anchor:
  // measured = between((-1.5, -2, 0), (-2, -2, -90 deg)) = (-0.5, 0, -90 deg).
  SlamConfig c = config();
  c.loop_max_reference_nodes = 1;
  const ClosureCandidate found = find(c, drifted_loop(20, 0.3, -0.2));
  ASSERT_EQ(ClosureOutcome::kFound, found.outcome);
  EXPECT_EQ(1, found.anchor);
  EXPECT_NEAR(-0.5, found.measured.x, 0.02);
  EXPECT_NEAR(0.0, found.measured.y, 0.02);
  EXPECT_NEAR(-kPi / 2, found.measured.theta, 0.01);
}

TEST(ClosureSearch, AScoreNoRealMatchReachesIsBelowScore) {
  // 1.0 needs every query point on a reference point's cell centre.
  SlamConfig c = config();
  c.loop_min_score = 1.0;
  const ClosureCandidate found = find(c, drifted_loop(20, 0.3, -0.2));
  EXPECT_EQ(ClosureOutcome::kBelowScore, found.outcome);
  EXPECT_TRUE(found.searched());
  EXPECT_FALSE(found.matched());
}

TEST(ClosureSearch, ASearchStoppedAtItsEvaluationCapTakesNothing) {
  SlamConfig c = config();
  c.loop_max_evaluations = 1000;  // fewer than one pass over the query's points at every rotation
  const ClosureCandidate found = find(c, drifted_loop(20, 0.3, -0.2));
  EXPECT_EQ(ClosureOutcome::kCapped, found.outcome);
  EXPECT_TRUE(found.searched());
  EXPECT_FALSE(found.matched());
}

}  // namespace
}  // namespace rbpf
