// LoopCloser's bookkeeping on a hand-built world: the square loop in a 10 m
// room (closure_world.h), fed to on_update one update at a time, nodes from
// update 20 on believed off by a drift the test chooses while their scans
// are taken at the truth. Every query is the current scan alone; the
// candidates lie 10 m of travel back, so the first search with candidates
// comes on the last side, when the believed pose is within node 0's window
// (1 + 0.03 x travel since node 0, about 1.45 m). Searches are 1 m apart.
#include "core/backend/loop_closer.h"
#include "core/slam_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "closure_world.h"

namespace rbpf {
namespace {

SlamConfig config() {
  SlamConfig c;
  c.loop_min_travel_m = 10.0;
  c.loop_query_travel_m = 0.0;
  c.loop_search_every_m = 1.0;
  c.max_range_m = 20.0;
  return c;  // loop_min_correction_m 0.25, loop_confirm_m 0.3 as by default
}

// The loop of `steps` steps; updates 20 to change - 1 believed (dx1, dy1)
// off, updates from `change` on (dx2, dy2) off.
test::TestPath drifted_loop(double dx1, double dy1, double dx2, double dy2, size_t change, int steps = 32) {
  test::TestPath path(test::square_room(5.0));
  const std::vector<Pose2> truth = test::square_loop(steps);
  for (size_t u = 0; u < truth.size(); ++u) {
    const Pose2 believed = u >= change ? test::shifted(truth[u], dx2, dy2)
                           : u >= 20   ? test::shifted(truth[u], dx1, dy1)
                                       : truth[u];
    path.add(truth[u], believed);
  }
  return path;
}
test::TestPath drifted_loop(double dx, double dy) { return drifted_loop(dx, dy, dx, dy, 1000); }

// on_update for updates first..last of `path`; the updates that returned poses.
std::vector<size_t> feed(LoopCloser& closer, const test::TestPath& path, size_t first, size_t last,
                         std::optional<std::vector<Pose2>>* poses = nullptr) {
  std::vector<size_t> corrected;
  for (size_t u = first; u <= last; ++u) {
    std::optional<std::vector<Pose2>> p = closer.on_update(path.up_to(u));
    if (!p) continue;
    corrected.push_back(u);
    if (poses) *poses = std::move(p);
  }
  return corrected;
}

double distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

TEST(LoopCloser, SearchesOnlyWithCandidatesAndThenEveryMetre) {
  // Believed (0.1, 0.05) off, update 30 (truth (-2, -1)) is the first within
  // node 0's window; the next search is 1 m on, at update 32, not 31.
  const test::TestPath path = drifted_loop(0.1, 0.05);
  const SlamConfig cfg = config();
  LoopCloser closer(cfg, cfg, cfg, cfg);
  feed(closer, path, 1, 29);
  EXPECT_EQ(0u, closer.stats().searches);
  feed(closer, path, 30, 30);
  EXPECT_EQ(1u, closer.stats().searches);
  feed(closer, path, 31, 31);
  EXPECT_EQ(1u, closer.stats().searches);
  feed(closer, path, 32, 32);
  EXPECT_EQ(2u, closer.stats().searches);
}

TEST(LoopCloser, ASmallCorrectionIsTakenWithoutARebuild) {
  // 0.11 m off, within the filter's reach (0.25 m): the closure is taken at
  // once, the graph optimised, but nothing is returned to rebuild.
  const test::TestPath path = drifted_loop(0.1, 0.05);
  const SlamConfig cfg = config();
  LoopCloser closer(cfg, cfg, cfg, cfg);
  EXPECT_TRUE(feed(closer, path, 1, 30).empty());
  const LoopStats& s = closer.stats();
  EXPECT_EQ(1u, s.found);
  EXPECT_EQ(1u, s.accepted);
  EXPECT_EQ(1u, s.optimisations);
  EXPECT_EQ(0u, s.corrections);
  ASSERT_EQ(1u, closer.closures().size());
  const LoopClosure& c = closer.closures()[0];
  EXPECT_TRUE(c.accepted);
  EXPECT_EQ(30, c.update);
  // Tied to node 0 (-2, -2, 0), nearest to the truth (-2, -1, -90 deg):
  // measured (0, 1, -90 deg).
  EXPECT_EQ(0, c.anchor_update);
  EXPECT_NEAR(0.0, c.measured.x, 0.02);
  EXPECT_NEAR(1.0, c.measured.y, 0.02);
  EXPECT_NEAR(-kPi / 2, c.measured.theta, 0.01);
  EXPECT_EQ(path.up_to(30).back()->pose.x, c.pose_before.x);
  EXPECT_LT(distance(c.pose_after, path.truth(30)), distance(c.pose_before, path.truth(30)));
  // No node moves beyond the filter's reach at the end either.
  EXPECT_FALSE(closer.final_correction(path.up_to(30)));
  EXPECT_FALSE(closer.stats().final_correction);
}

TEST(LoopCloser, ALargeCorrectionWaitsForASecondSearchThatAgrees) {
  // 0.36 m off: the search at update 29 is held; the one at 31 makes the
  // same correction of the world, so both are taken and the path returned.
  const test::TestPath path = drifted_loop(0.3, -0.2);
  const SlamConfig cfg = config();
  LoopCloser closer(cfg, cfg, cfg, cfg);
  EXPECT_TRUE(feed(closer, path, 1, 29).empty());
  EXPECT_EQ(1u, closer.stats().found);
  EXPECT_EQ(0u, closer.stats().accepted);
  EXPECT_TRUE(closer.closures().empty());  // logged when decided
  EXPECT_TRUE(feed(closer, path, 30, 30).empty());

  std::optional<std::vector<Pose2>> poses;
  EXPECT_EQ(std::vector<size_t>{31}, feed(closer, path, 31, 31, &poses));
  ASSERT_TRUE(poses);
  ASSERT_EQ(32u, poses->size());
  EXPECT_LT(distance(poses->back(), path.truth(31)), 0.05);
  const LoopStats& s = closer.stats();
  EXPECT_EQ(2u, s.accepted);
  EXPECT_EQ(1u, s.corrections);
  EXPECT_EQ(0u, s.rejected_unconfirmed);
  ASSERT_EQ(2u, closer.closures().size());
  EXPECT_EQ(29, closer.closures()[0].update);
  EXPECT_TRUE(closer.closures()[0].accepted);
  EXPECT_EQ(31, closer.closures()[1].update);
  EXPECT_TRUE(closer.closures()[1].accepted);
  EXPECT_EQ(2u, closer.take_new_closures().size());
  EXPECT_TRUE(closer.take_new_closures().empty());
}

TEST(LoopCloser, ALargeCorrectionTheNextSearchContradictsIsDropped) {
  // Update 29 believed (0.3, -0.2) off, update 31 (-0.3, 0.2): the two
  // corrections differ by 0.72 m, more than loop_confirm_m. The first is
  // dropped; the second, as large, waits in its turn.
  const test::TestPath path = drifted_loop(0.3, -0.2, -0.3, 0.2, 30);
  const SlamConfig cfg = config();
  LoopCloser closer(cfg, cfg, cfg, cfg);
  EXPECT_TRUE(feed(closer, path, 1, 32).empty());
  const LoopStats& s = closer.stats();
  EXPECT_EQ(2u, s.found);
  EXPECT_EQ(0u, s.accepted);
  EXPECT_EQ(1u, s.rejected_unconfirmed);
  EXPECT_EQ(0u, s.optimisations);
  ASSERT_EQ(1u, closer.closures().size());
  EXPECT_EQ(29, closer.closures()[0].update);
  EXPECT_FALSE(closer.closures()[0].accepted);
  EXPECT_FALSE(closer.final_correction(path.all()));  // no closure in the graph
}

TEST(LoopCloser, AClosureTheAcceptedOnesContradictIsPruned) {
  // Once round and on: updates 20 to 32 believed 0.15 m off along +x, from
  // 33 on 0.15 m off along -x. The closures at 30 and 32 agree (each a small
  // correction, taken at once); the one at 35 needs the chain between 32 and
  // 33 to be 0.3 m wrong: it is dropped, nothing is returned.
  const test::TestPath path = drifted_loop(0.15, 0.0, -0.15, 0.0, 33, 36);
  const SlamConfig cfg = config();
  LoopCloser closer(cfg, cfg, cfg, cfg);
  EXPECT_TRUE(feed(closer, path, 1, 34).empty());
  EXPECT_EQ(2u, closer.stats().accepted);
  EXPECT_EQ(2u, closer.stats().optimisations);
  EXPECT_TRUE(feed(closer, path, 35, 35).empty());
  const LoopStats& s = closer.stats();
  EXPECT_EQ(3u, s.found);
  EXPECT_EQ(2u, s.accepted);
  EXPECT_EQ(1u, s.rejected_inconsistent);
  EXPECT_EQ(3u, s.optimisations);
  ASSERT_EQ(3u, closer.closures().size());
  EXPECT_EQ(35, closer.closures()[2].update);
  EXPECT_FALSE(closer.closures()[2].accepted);
}

TEST(LoopCloser, TheFinalCorrectionTakesWhatMovesAnyNode) {
  // The confirmed closures of the large drift, the path left as believed
  // (no rebase): optimising again moves the drifted nodes by decimetres.
  const test::TestPath path = drifted_loop(0.3, -0.2);
  const SlamConfig cfg = config();
  LoopCloser closer(cfg, cfg, cfg, cfg);
  feed(closer, path, 1, 32);
  ASSERT_EQ(2u, closer.stats().accepted);
  const std::optional<std::vector<Pose2>> poses = closer.final_correction(path.all());
  ASSERT_TRUE(poses);
  EXPECT_TRUE(closer.stats().final_correction);
  EXPECT_LT(distance(poses->back(), path.truth(32)), 0.05);
}

TEST(LoopCloser, NoClosureNoFinalCorrection) {
  const test::TestPath path = drifted_loop(0.3, -0.2);
  const SlamConfig cfg = config();
  LoopCloser closer(cfg, cfg, cfg, cfg);
  EXPECT_FALSE(closer.final_correction(path.all()));
}

}  // namespace
}  // namespace rbpf
