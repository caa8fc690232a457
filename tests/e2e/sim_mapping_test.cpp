// End to end on the built-in world: simulate a log, map it, score it.
#include <gtest/gtest.h>

#include <algorithm>

#include "../io/io_test_util.h"
#include "core/slam_config.h"
#include "mapping_pipeline.h"
#include "sim/simulator.h"

namespace rbpf {
namespace {

TEST(SimMapping, OfficeWorldTrajectoryWithinFiveCentimetres) {
  test::TempDir dir;
  SimulatorOptions sim;  // the default world, ~5 minutes, two laps
  simulate(sim, dir.file("office.clf"), dir.file("office.gt.txt"), dir.file("office.relations"));

  SlamConfig config;  // GMapping's defaults, N = 30
  const test::PipelineResult r =
      test::map_and_evaluate(dir.file("office.clf"), dir.file("office.relations"), config);

  EXPECT_EQ(r.eval.matched, r.eval.relations);
  EXPECT_GT(r.eval.relations, 100u);
  EXPECT_LE(r.eval.trans_m.mean, 0.05) << "rotational " << r.eval.rot_deg.mean << " deg";
  EXPECT_LE(r.eval.rot_deg.mean, 1.5);
  EXPECT_GT(r.stats.updates, 100u);

  // The map has walls and free space, and most of it is known.
  const auto occupied = std::count(r.map.cells.begin(), r.map.cells.end(), int8_t{100});
  const auto free_cells = std::count(r.map.cells.begin(), r.map.cells.end(), int8_t{0});
  EXPECT_GT(occupied, 1000);
  EXPECT_GT(free_cells, 10 * occupied);
}

TEST(SimMapping, BeatsRawOdometryByFar) {
  test::TempDir dir;
  SimulatorOptions sim;
  sim.duration_s = 150.0;  // one lap
  sim.seed = 7;
  simulate(sim, dir.file("a.clf"), dir.file("a.gt.txt"), dir.file("a.relations"));

  // Raw odometry, scored the same way.
  std::vector<TimedPose> odometry;
  CarmenReader reader(dir.file("a.clf"));
  LaserScan scan;
  while (reader.next_scan(scan)) odometry.push_back({scan.timestamp_s, scan.odometry});
  const EvaluationResult odo = evaluate_relations(odometry, read_relations(dir.file("a.relations")));

  const test::PipelineResult slam =
      test::map_and_evaluate(dir.file("a.clf"), dir.file("a.relations"), SlamConfig{});
  EXPECT_LT(slam.eval.trans_m.mean, 0.5 * odo.trans_m.mean);
}

}  // namespace
}  // namespace rbpf
