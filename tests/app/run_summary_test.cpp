// run_summary_json on hand-made runs: the schema's keys, and the values it
// derives (means, the closures' corrections, the rebuild time, the RSS trace's
// updates, the LCM total) worked out by hand; the health block's keys and
// what it copies from the report.
#include "app/run_summary.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rbpf {
namespace {

std::vector<std::string> keys_of(const nlohmann::json& j) {
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  return keys;
}

TEST(RunSummaryTest, AnEmptyRunHasEveryKeyButLcm) {
  RunSummary run;
  run.log = "office.clf";
  run.source_summary = {{"lines", 7}};
  run.config = {{"particles", 30}};
  const nlohmann::json j = run_summary_json(run);
  // nlohmann::json keeps an object's keys sorted: this is the file's order.
  EXPECT_EQ(keys_of(j), (std::vector<std::string>{"config", "filter", "health", "log", "loop_closure", "map_written",
                                                   "memory", "memory_budget", "memory_trace", "out_of_memory",
                                                   "refinement", "rss_trace", "save", "scans", "time_s", "tracker", "update_ms"}));
  EXPECT_EQ(j["log"], "office.clf");
  EXPECT_EQ(j["config"], run.config);
  EXPECT_EQ(keys_of(j["scans"]), (std::vector<std::string>{"beams_hit", "lines", "odometry_jumps", "processed",
                                                           "rejected_invalid", "time_backwards"}));
  EXPECT_EQ(j["scans"]["lines"], 7);
  EXPECT_TRUE(j["out_of_memory"].is_null());
  EXPECT_EQ(j["update_ms"]["mean"], 0.0);  // no update: 0, not a division by zero
  EXPECT_TRUE(j["loop_closure"]["closures"].is_array());
  EXPECT_TRUE(j["loop_closure"]["closures"].empty());
  EXPECT_TRUE(j["refinement"]["rounds"].empty());
  EXPECT_EQ(j["memory_trace"]["columns"],
            nlohmann::json({"update", "particles", "filter_bytes", "map_bytes", "trajectory_bytes", "map_area_m2"}));
  EXPECT_EQ(j["save"], nlohmann::json({{"count", 0}, {"final", false}, {"at_scan", 0}}));
}

TEST(RunSummaryTest, TheFiltersCountsGoUnderScansBesideTheSources) {
  RunSummary run;
  run.source_summary = {{"processed", 99}, {"skipped_lines", 2}};
  run.filter.updates = 4;
  run.filter.scans = 6;
  run.filter.rejected_invalid = 1;
  run.filter.beams_hit = 300;
  const nlohmann::json j = run_summary_json(run);
  EXPECT_EQ(j["scans"]["processed"], 4);  // the filter's, over the source's
  EXPECT_EQ(j["scans"]["skipped_lines"], 2);
  EXPECT_EQ(j["scans"]["rejected_invalid"], 1);
  EXPECT_EQ(j["scans"]["beams_hit"], 300);
  EXPECT_EQ(j["filter"]["updates"], 4);
  EXPECT_EQ(j["save"]["at_scan"], 6);
}

TEST(RunSummaryTest, DerivedValuesAreWorkedOutFromTheCounters) {
  RunSummary run;
  run.filter.updates = 4;
  run.filter.total_update_s = 2.0;  // 0.5 s an update
  run.filter.max_update_s = 0.25;
  run.max_update_with_loop_closure_s = 0.75;
  run.filter.phases.rebase_s = 3.0;
  run.refinement.rebuild_s = 1.0;  // the rebuilds inside the rebase time: 2 s are the loop closure's
  run.refinement.rounds = {{0.1, 0.2, 0.03}, {0.01, 0.02, 0.003}};
  run.refine_rounds_asked = 10;
  LoopClosure c;
  c.update = 40;
  c.anchor_update = 3;
  c.pose_before = {1.0, 1.0, 3.0};
  c.pose_after = {4.0, 5.0, -3.0};  // 3-4-5: 5 m; -6 rad wraps to 2 pi - 6
  run.closures = {c};
  run.memory.tile_bytes = 100;
  run.memory.tile_index_bytes = 20;
  run.memory.trajectory_bytes = 3;
  run.memory.scan_record_bytes = 4;
  run.memory.back_end_bytes = 5;
  run.tracker.time_s = 0.125;
  run.tracker.disagreements = 7;
  const nlohmann::json j = run_summary_json(run);
  // Measured times only under time_s (what the determinism check strips).
  EXPECT_DOUBLE_EQ(j["time_s"]["tracker"].get<double>(), 0.125);
  EXPECT_FALSE(j["tracker"].contains("time_s"));
  EXPECT_EQ(j["tracker"]["disagreements"], 7);
  EXPECT_DOUBLE_EQ(j["update_ms"]["mean"].get<double>(), 500.0);
  EXPECT_DOUBLE_EQ(j["update_ms"]["max"].get<double>(), 250.0);
  EXPECT_DOUBLE_EQ(j["update_ms"]["max_with_loop_closure"].get<double>(), 750.0);
  EXPECT_DOUBLE_EQ(j["loop_closure"]["time_s"]["rebuild"].get<double>(), 2.0);
  const nlohmann::json& closure = j["loop_closure"]["closures"].at(0);
  EXPECT_EQ(closure["update"], 40);
  EXPECT_EQ(closure["anchor_update"], 3);
  EXPECT_DOUBLE_EQ(closure["correction_m"].get<double>(), 5.0);
  EXPECT_NEAR(closure["correction_rad"].get<double>(), 2 * M_PI - 6.0, 1e-12);
  EXPECT_EQ(j["refinement"]["rounds_asked"], 10);
  EXPECT_EQ(j["refinement"]["rounds_done"], 2);
  EXPECT_DOUBLE_EQ(j["refinement"]["rounds"][1]["max_move_m"].get<double>(), 0.02);
  EXPECT_EQ(j["memory"]["filter_bytes"], 132);  // 100 + 20 + 3 + 4 + 5
  EXPECT_EQ(j["memory"]["loop_closure_bytes"], 5);

  run.refinement.rebuild_s = 4.0;  // more than the rebase time: never negative
  EXPECT_EQ(run_summary_json(run)["loop_closure"]["time_s"]["rebuild"], 0.0);
}

TEST(RunSummaryTest, TheRssTraceNamesTheUpdatesItWasMeasuredAt) {
  RunSummary run;
  run.filter.memory_trace = {{1, 30, 1000, 800, 200, 4.5}, {5, 30, 2000, 1600, 400, 9.0}, {9, 20, 2500, 2000, 500, 12.0}};
  run.rss_trace = {111, 222};  // measured at the first two samples only
  const nlohmann::json j = run_summary_json(run);
  EXPECT_EQ(j["memory_trace"]["rows"].size(), 3u);
  EXPECT_EQ(j["memory_trace"]["rows"][1], nlohmann::json({5, 30, 2000, 1600, 400, 9.0}));
  EXPECT_EQ(j["rss_trace"]["update"], nlohmann::json({1, 5}));
  EXPECT_EQ(j["rss_trace"]["rss_bytes"], nlohmann::json({111, 222}));
}

TEST(RunSummaryTest, PublishedTrafficIsSummedOverTheChannels) {
  RunSummary run;
  run.published = true;
  run.lcm_traffic["RBPF_MAP"] = {2, 100, 80};
  run.lcm_traffic["RBPF_POSE"] = {10, 50, 5};
  run.lcm_map_versions = 3;
  const nlohmann::json j = run_summary_json(run);
  ASSERT_TRUE(j.contains("lcm"));
  EXPECT_EQ(j["lcm"]["bytes"], 150);
  EXPECT_EQ(j["lcm"]["map_versions"], 3);
  EXPECT_EQ(j["lcm"]["channels"]["RBPF_MAP"],
            nlohmann::json({{"messages", 2}, {"bytes", 100}, {"max_message_bytes", 80}}));
}

TEST(RunSummaryTest, TheOutcomeAndTheSave) {
  RunSummary run;
  run.out_of_memory = "scan 12 (30 particles, RSS 900 MiB)";
  run.map_written = false;
  run.saves = 3;
  run.final_save = true;
  run.seed = 18446744073709551615u;  // written whole, not as a double
  run.memory_budget_bytes = 1u << 20;
  const nlohmann::json j = run_summary_json(run);
  EXPECT_EQ(j["out_of_memory"], "scan 12 (30 particles, RSS 900 MiB)");
  EXPECT_EQ(j["map_written"], false);
  EXPECT_EQ(j["save"]["count"], 3);
  EXPECT_EQ(j["save"]["final"], true);
  EXPECT_NE(j.dump().find("\"seed\":18446744073709551615"), std::string::npos);
  EXPECT_EQ(j["memory_budget"]["budget_bytes"], 1048576);
}

TEST(RunSummaryTest, TheHealthBlockHasTheVerdictItsReasonsAndEveryCheck) {
  RunSummary run;
  run.filter.updates = 200;
  run.filter.low_score_updates = 50;  // 25%: lost
  run.filter.guard_lost = 4;          // 2%: degraded
  run.filter.particle_updates = 6000;
  run.loop.added_to_graph = 8;
  run.loop.rejected_inconsistent = 1;
  run.health = assess_health(health_inputs(run.filter, run.loop));
  const nlohmann::json j = run_summary_json(run);
  const nlohmann::json& h = j["health"];
  EXPECT_EQ(keys_of(h), (std::vector<std::string>{"checks", "reasons", "verdict"}));
  EXPECT_EQ(h["verdict"], "lost");
  ASSERT_EQ(h["reasons"].size(), 2u);
  EXPECT_EQ(h["reasons"][0], run.health.reasons[0]);
  EXPECT_EQ(keys_of(h["checks"]),
            (std::vector<std::string>{"guard_lost", "loop_inconsistent", "low_score", "no_motion", "tracker",
                                      "unmatched"}));
  const nlohmann::json& low = h["checks"]["low_score"];
  EXPECT_EQ(keys_of(low), (std::vector<std::string>{"count", "degraded_at", "level", "lost_at", "of", "share"}));
  EXPECT_EQ(low["count"], 50);
  EXPECT_EQ(low["of"], 200);
  EXPECT_DOUBLE_EQ(low["share"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(low["degraded_at"].get<double>(), HealthLimits::kLowScoreDegraded);
  EXPECT_DOUBLE_EQ(low["lost_at"].get<double>(), HealthLimits::kLowScoreLost);
  EXPECT_EQ(low["level"], "lost");
  EXPECT_EQ(h["checks"]["guard_lost"]["level"], "degraded");
  EXPECT_EQ(h["checks"]["loop_inconsistent"]["count"], 1);
  EXPECT_EQ(h["checks"]["loop_inconsistent"]["of"], 8);
  EXPECT_EQ(h["checks"]["loop_inconsistent"]["level"], "ok");  // one event: under the minimum
  EXPECT_TRUE(h["checks"]["tracker"]["lost_at"].is_null());     // the tracker never calls a run lost
  EXPECT_EQ(h["checks"]["tracker"]["of"], 0);
  // The counters behind it are in their own blocks too.
  EXPECT_EQ(j["filter"]["low_score_updates"], 50);
  EXPECT_EQ(j["filter"]["particle_updates"], 6000);
  EXPECT_EQ(j["loop_closure"]["added_to_graph"], 8);

  run.health = assess_health(HealthInputs{});
  EXPECT_EQ(run_summary_json(run)["health"]["verdict"], "ok");
  EXPECT_TRUE(run_summary_json(run)["health"]["reasons"].empty());
  EXPECT_TRUE(run_summary_json(run)["health"]["reasons"].is_array());
}

}  // namespace
}  // namespace rbpf
