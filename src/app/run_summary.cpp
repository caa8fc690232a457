#include "app/run_summary.h"

#include <algorithm>
#include <cmath>

#include "core/common/pose.h"

namespace rbpf {

nlohmann::json health_json(const HealthReport& health) {
  nlohmann::json checks = nlohmann::json::object();
  for (const HealthCheck& c : health.checks)
    checks[c.name] = {{"count", c.count},
                      {"of", c.total},
                      {"share", c.share},
                      {"degraded_at", c.degraded_at},
                      {"lost_at", c.lost_at > 0.0 ? nlohmann::json(c.lost_at) : nlohmann::json()},
                      {"level", health_verdict_name(c.level)}};
  return {{"verdict", health_verdict_name(health.verdict)}, {"reasons", health.reasons}, {"checks", checks}};
}

nlohmann::json run_summary_json(const RunSummary& run) {
  const FilterStats& s = run.filter;
  const FilterMemory& m = run.memory;
  const double mean_update_s = s.updates ? s.total_update_s / static_cast<double>(s.updates) : 0.0;
  nlohmann::json j;
  j["log"] = run.log;
  j["scans"] = run.source_summary;
  j["scans"]["processed"] = s.updates;
  j["scans"]["rejected_invalid"] = s.rejected_invalid;
  j["scans"]["beams_hit"] = s.beams_hit;
  j["scans"]["time_backwards"] = s.time_backwards;
  j["scans"]["odometry_jumps"] = s.odometry_jumps;
  j["filter"] = {{"updates", s.updates},         {"resamplings", s.resamplings},
                 {"unmatched", s.unmatched},     {"particle_updates", s.particle_updates},
                 {"low_score_updates", s.low_score_updates}, {"last_neff", s.last_neff},
                 {"score_evaluations", s.score_evaluations}, {"guard_searches", s.guard_searches}, {"guard_lost", s.guard_lost},
                 {"guard_particles_moved", s.guard_particles_moved},
                 {"particles_requested", run.particles_requested},
                 {"particles_final", run.particles_final}, {"threads", run.threads},
                 {"seed", run.seed}};
  j["time_s"] = {{"total", run.wall_s},
                 {"updates", s.total_update_s},
                 {"motion", s.phases.motion_s},
                 {"matching", s.phases.matching_s},
                 {"weighting", s.phases.weighting_s},
                 {"resampling", s.phases.resampling_s},
                 {"map_update", s.phases.map_update_s},
                 {"tracker", run.tracker.time_s}};
  const LoopStats& ls = run.loop;
  const RefinementStats& refinement = run.refinement;
  const TrackerStats& t = run.tracker;
  j["tracker"] = {{"enabled", run.tracker_enabled}, {"corrects_odometry", run.tracker_corrects_odometry}, {"scans", t.scans}, {"unmatched", t.unmatched},
                  {"searches", t.searches}, {"searches_taken", t.searches_taken},
                  {"odometry_faults", t.odometry_faults}, {"disagreements", t.disagreements},
                  {"passed_on", t.passed_on}, {"wheel_odometry", t.wheel_odometry}, {"laser_only", t.laser_only},
                  {"max_correction_m", t.max_correction_m}, {"max_correction_rad", t.max_correction_rad}};
  j["loop_closure"] = {{"enabled", run.loop_closure_enabled},
                       {"searches", ls.searches},
                       {"found", ls.found},
                       {"accepted", ls.accepted},
                       {"added_to_graph", ls.added_to_graph},
                       {"rejected_ambiguous", ls.rejected_ambiguous},
                       {"rejected_inconsistent", ls.rejected_inconsistent},
                       {"rejected_unconfirmed", ls.rejected_unconfirmed},
                       {"capped", ls.capped},
                       {"optimisations", ls.optimisations},
                       {"corrections", ls.corrections},
                       {"final_correction", ls.final_correction},
                       {"time_s", {{"search", ls.search_s},
                                   {"max_search", ls.max_search_s},
                                   {"optimise", ls.optimise_s},
                                   {"max_optimise", ls.max_optimise_s},
                                   {"rebuild", std::max(0.0, s.phases.rebase_s - refinement.rebuild_s)}}}};
  nlohmann::json rounds = nlohmann::json::array();
  for (const RefinementRound& r : refinement.rounds)
    rounds.push_back({{"mean_move_m", r.mean_move_m}, {"max_move_m", r.max_move_m}, {"mean_turn_rad", r.mean_turn_rad}});
  // Done at the end of the run: a periodic save has none (rounds_done 0).
  j["refinement"] = {{"rounds_asked", run.refine_rounds_asked}, {"rounds_done", refinement.rounds.size()},
                     {"out_of_memory", run.refinement_out_of_memory}, {"rounds", rounds},
                     {"time_s", {{"match", refinement.match_s}, {"rebuild", refinement.rebuild_s}}}};
  nlohmann::json closures = nlohmann::json::array();
  for (const LoopClosure& c : run.closures)
    closures.push_back({{"update", c.update}, {"anchor_update", c.anchor_update}, {"score", c.score},
                        {"second_score", c.second_score}, {"accepted", c.accepted},
                        {"correction_m", std::hypot(c.pose_after.x - c.pose_before.x, c.pose_after.y - c.pose_before.y)},
                        {"correction_rad", normalize_angle(c.pose_after.theta - c.pose_before.theta)}});
  j["loop_closure"]["closures"] = closures;
  // max: the filter's longest update; max_with_loop_closure: with its loop search, optimisation and rebase.
  j["update_ms"] = {{"mean", 1e3 * mean_update_s}, {"max", 1e3 * s.max_update_s},
                    {"max_with_loop_closure", 1e3 * run.max_update_with_loop_closure_s}};
  j["memory"] = {{"peak_rss_bytes", run.peak_rss_bytes},
                 {"filter_bytes", m.total_bytes()},
                 {"unique_tiles", m.unique_tiles},
                 {"unique_blocks", m.unique_blocks},
                 {"tile_bytes", m.tile_bytes},
                 {"tile_index_bytes", m.tile_index_bytes},
                 {"trajectory_nodes", m.trajectory_nodes},
                 {"trajectory_bytes", m.trajectory_bytes},
                 {"loop_closure_bytes", m.back_end_bytes}};
  nlohmann::json changes = nlohmann::json::array();
  for (const ParticleCountChange& e : s.particle_changes)
    changes.push_back({{"update", e.update}, {"from", e.from}, {"to", e.to}, {"held_bytes", e.held_bytes}});
  j["memory_budget"] = {{"budget_bytes", run.memory_budget_bytes},
                        {"particle_changes", changes},
                        {"over_budget_with_one_particle", s.over_budget_with_one_particle}};
  nlohmann::json trace = nlohmann::json::array();
  for (const MemorySample& ms : s.memory_trace)
    trace.push_back({ms.update, ms.particles, ms.filter_bytes, ms.map_bytes, ms.trajectory_bytes, ms.map_area_m2});
  j["memory_trace"] = {
      {"columns", {"update", "particles", "filter_bytes", "map_bytes", "trajectory_bytes", "map_area_m2"}},
      {"rows", trace}};
  // The RSS at the same samples: measured, so it differs from run to run
  // (kept apart from the trace, which is identical for any thread count).
  nlohmann::json rss_updates = nlohmann::json::array();
  for (size_t i = 0; i < s.memory_trace.size() && i < run.rss_trace.size(); ++i)
    rss_updates.push_back(s.memory_trace[i].update);
  j["rss_trace"] = {{"update", rss_updates}, {"rss_bytes", run.rss_trace}};
  if (run.published) {
    nlohmann::json channels = nlohmann::json::object();
    size_t bytes = 0;
    for (const auto& [name, t] : run.lcm_traffic) {
      channels[name] = {{"messages", t.messages}, {"bytes", t.bytes}, {"max_message_bytes", t.max_bytes}};
      bytes += t.bytes;
    }
    j["lcm"] = {{"channels", channels}, {"bytes", bytes}, {"map_versions", run.lcm_map_versions}};
  }
  // null, or where the run stopped for want of memory (the outputs end there).
  j["out_of_memory"] = run.out_of_memory.empty() ? nlohmann::json() : nlohmann::json(run.out_of_memory);
  j["map_written"] = run.map_written;  // false: rendering it ran out of memory
  // Which save this set of files is: periodic ones (--save-every) are not final.
  j["save"] = {{"count", run.saves}, {"final", run.final_save}, {"at_scan", s.scans}};
  if (!run.laser_time_offset.is_null()) j["laser_time_offset"] = run.laser_time_offset;
  j["health"] = health_json(run.health);
  j["config"] = run.config;
  return j;
}

}  // namespace rbpf
