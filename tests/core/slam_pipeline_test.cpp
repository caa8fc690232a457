// SlamPipeline on the room world (room_world.h), with perfect odometry and
// the loop closure off: which scans are updates (linear_update_m,
// angular_update_rad), that the others are counted as scans only, and that
// finish() runs the refinement rounds once.
#include "core/slam_pipeline.h"

#include <vector>

#include <gtest/gtest.h>

#include "room_world.h"

namespace rbpf {
namespace {

SlamConfig room_config() {
  SlamConfig c;
  c.particles = 4;
  c.threads = 1;
  c.seed = 3;
  c.max_range_m = 20.0;
  c.usable_range_m = 20.0;
  c.loop_closure = false;
  c.refine_rounds = 0;
  // straight_run's 0.2 m steps: the third step after an update makes 0.6 m,
  // the first past 0.5 m whichever way 3 x 0.2 rounds.
  c.linear_update_m = 0.5;
  c.angular_update_rad = 100.0;
  c.temporal_update_s = -1.0;
  return c;
}

// Which of `scans` the pipeline reported as updates.
std::vector<int> updates_of(SlamPipeline& pipeline, const std::vector<LaserScan>& scans) {
  std::vector<int> updates;
  for (size_t k = 0; k < scans.size(); ++k)
    if (pipeline.process(scans[k])) updates.push_back(static_cast<int>(k));
  return updates;
}

TEST(SlamPipelineTest, UpdatesEveryLinearUpdateMAndCountsTheScansBetween) {
  SlamPipeline pipeline(room_config());
  // The first scan starts the map; then every third: 0.6 m since the last.
  EXPECT_EQ(updates_of(pipeline, test::straight_run(10)), (std::vector<int>{0, 3, 6, 9}));
  const FilterStats& s = pipeline.filter().stats();
  EXPECT_EQ(s.scans, 10u);
  EXPECT_EQ(s.updates, 4u);  // the 6 scans between them are skipped
  EXPECT_FALSE(pipeline.corrected());
  EXPECT_GE(pipeline.max_update_s(), s.max_update_s);  // the pipeline's includes the filter's
}

TEST(SlamPipelineTest, UpdatesEveryAngularUpdateRadTurningInPlace) {
  SlamConfig c = room_config();
  c.linear_update_m = 100.0;
  c.angular_update_rad = 0.25;  // 0.1 rad a scan: the third turn after an update is past it
  SlamPipeline pipeline(c);
  std::vector<LaserScan> scans;
  for (int k = 0; k < 8; ++k) scans.push_back(test::room_scan({0.0, 0.0, 0.1 * k}, 10.0 + 0.1 * k));
  EXPECT_EQ(updates_of(pipeline, scans), (std::vector<int>{0, 3, 6}));
  EXPECT_EQ(pipeline.filter().stats().scans, 8u);
  EXPECT_EQ(pipeline.filter().stats().updates, 3u);
}

TEST(SlamPipelineTest, FinishRunsTheRefinementRoundsOnce) {
  SlamConfig c = room_config();
  c.refine_rounds = 2;
  SlamPipeline pipeline(c);
  updates_of(pipeline, test::straight_run(10));
  EXPECT_TRUE(pipeline.refinement().rounds.empty());  // only at the end
  const size_t rebases_before = pipeline.filter().stats().rebases;
  pipeline.finish();
  EXPECT_EQ(pipeline.refinement().rounds.size(), 2u);
  EXPECT_EQ(pipeline.filter().stats().rebases, rebases_before + 2);  // one rebase a round
  pipeline.finish();  // once: a no-op now
  EXPECT_EQ(pipeline.refinement().rounds.size(), 2u);
  EXPECT_EQ(pipeline.filter().stats().rebases, rebases_before + 2);
}

TEST(SlamPipelineTest, FinishWithoutRoundsOrWithoutAPathDoesNothing) {
  SlamPipeline no_rounds(room_config());
  updates_of(no_rounds, test::straight_run(4));
  no_rounds.finish();
  EXPECT_TRUE(no_rounds.refinement().rounds.empty());
  EXPECT_EQ(no_rounds.filter().stats().rebases, 0u);

  SlamConfig c = room_config();
  c.refine_rounds = 2;
  SlamPipeline one_update(c);
  updates_of(one_update, test::straight_run(2));  // one node: no path to refine
  one_update.finish();
  EXPECT_TRUE(one_update.refinement().rounds.empty());
}

}  // namespace
}  // namespace rbpf
