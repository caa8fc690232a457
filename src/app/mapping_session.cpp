#include "app/mapping_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <new>
#include <stdexcept>

#include "app/config_fields.h"
#include "app/resource_usage.h"
#include "io/file_output.h"
#include "io/map_writer.h"
#include "io/trajectory_io.h"

namespace rbpf {

void prepare_output_dir(const std::string& out_dir) {
  namespace fs = std::filesystem;
  const std::string where = "--out " + out_dir + ": ";
  if (out_dir.empty()) throw std::runtime_error("--out: the output directory must not be empty");
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec))
    throw std::runtime_error(where + "exists and is not a directory");
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(where + "cannot create the directory: " + ec.message());
  const std::string probe = (fs::path(out_dir) / ".rbpf-slam-write-probe").string();
  try {
    io_detail::write_whole_file(probe, "probe\n");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + "cannot write there (" + e.what() + ")");
  }
  fs::remove(probe, ec);
}

MappingSession::MappingSession(const SlamConfig& config, std::unique_ptr<SlamPublisher> publisher,
                               std::string source)
    : config_(config), pipeline_(config), publisher_(std::move(publisher)), source_(std::move(source)) {
  out_of_memory_.reserve(kOutOfMemoryTextBytes);  // written where memory ran out: no allocation then
}

NodeCounters MappingSession::with_rss(NodeCounters counters) const {
  counters.rss_bytes = static_cast<int64_t>(current_rss_bytes());
  counters.source = source_;
  return counters;
}

bool MappingSession::process(const LaserScan& scan, NodeCounters counters) {
  if (!out_of_memory_.empty()) throw std::logic_error("MappingSession::process after running out of memory");
  try {
    process_scan(scan, counters);
  } catch (const std::bad_alloc&) {
    // In the filter's update, or in what follows it here (the publisher
    // renders the best map). Nothing in this handler allocates; what the
    // other particles held makes room for rendering the best one's map in
    // finish().
    char what[kOutOfMemoryTextBytes];
    std::snprintf(what, sizeof what, "scan %zu (%zu particles, RSS %.0f MiB)", pipeline_.filter().stats().scans,
                  pipeline_.filter().particles().size(), static_cast<double>(current_rss_bytes()) / 1048576.0);
    out_of_memory_.assign(what);
    pipeline_.filter().keep_only_best();
    release_free_memory();
    return false;
  }
  return true;
}

void MappingSession::process_scan(const LaserScan& scan, const NodeCounters& counters) {
  pipeline_.process(scan);
  const FilterStats& s = pipeline_.filter().stats();
  if (s.memory_trace.size() > rss_trace_.size()) rss_trace_.push_back(current_rss_bytes());
  if (s.particle_changes.size() > changes_seen_) {
    if (changes_seen_ == 0) {
      const ParticleCountChange& c = s.particle_changes[0];
      std::fprintf(stderr,
                   "\nmemory budget: %.0f MiB held, lowering particles from %d to %d "
                   "(further changes are listed in summary.json)\n",
                   c.held_bytes / 1048576.0, c.from, c.to);
    }
    changes_seen_ = s.particle_changes.size();
    if (s.particle_changes.back().to < s.particle_changes.back().from) release_free_memory();
  }
  if (publisher_ && s.updates > updates_seen_) publisher_->on_update(pipeline_.filter(), with_rss(counters));
  if (publisher_ && s.updates > updates_seen_)
    publisher_->on_closures(pipeline_.filter(), pipeline_.take_new_closures(), pipeline_.corrected(),
                            with_rss(counters));
  updates_seen_ = s.updates;
}

nlohmann::json MappingSession::summary_json(const nlohmann::json& source_summary, double wall_s) const {
  const FilterStats& s = pipeline_.filter().stats();
  const FilterMemory m = pipeline_.filter().memory();
  const double mean_update_s = s.updates ? s.total_update_s / static_cast<double>(s.updates) : 0.0;
  nlohmann::json j;
  j["log"] = source_;
  j["scans"] = source_summary;
  j["scans"]["processed"] = s.updates;
  j["scans"]["rejected_invalid"] = s.rejected_invalid;
  j["scans"]["beams_hit"] = s.beams_hit;
  j["scans"]["time_backwards"] = s.time_backwards;
  j["scans"]["odometry_jumps"] = s.odometry_jumps;
  j["filter"] = {{"updates", s.updates},         {"resamplings", s.resamplings},
                 {"unmatched", s.unmatched},     {"last_neff", s.last_neff},
                 {"score_evaluations", s.score_evaluations}, {"guard_searches", s.guard_searches}, {"guard_lost", s.guard_lost},
                 {"guard_particles_moved", s.guard_particles_moved},
                 {"particles_requested", config_.particles},
                 {"particles_final", pipeline_.filter().particles().size()}, {"threads", pipeline_.filter().threads()},
                 {"seed", config_.seed}};
  j["time_s"] = {{"total", wall_s},
                 {"updates", s.total_update_s},
                 {"motion", s.phases.motion_s},
                 {"matching", s.phases.matching_s},
                 {"weighting", s.phases.weighting_s},
                 {"resampling", s.phases.resampling_s},
                 {"map_update", s.phases.map_update_s}};
  const LoopStats& ls = pipeline_.loop_closer().stats();
  const RefinementStats& refinement = pipeline_.refinement();
  j["loop_closure"] = {{"enabled", config_.loop_closure},
                       {"searches", ls.searches},
                       {"found", ls.found},
                       {"accepted", ls.accepted},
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
  j["refinement"] = {{"rounds_asked", config_.refine_rounds}, {"rounds_done", refinement.rounds.size()},
                     {"out_of_memory", refinement_out_of_memory_}, {"rounds", rounds},
                     {"time_s", {{"match", refinement.match_s}, {"rebuild", refinement.rebuild_s}}}};
  nlohmann::json closures = nlohmann::json::array();
  for (const LoopClosure& c : pipeline_.loop_closer().closures())
    closures.push_back({{"update", c.update}, {"anchor_update", c.anchor_update}, {"score", c.score},
                        {"second_score", c.second_score}, {"accepted", c.accepted},
                        {"correction_m", std::hypot(c.pose_after.x - c.pose_before.x, c.pose_after.y - c.pose_before.y)},
                        {"correction_rad", normalize_angle(c.pose_after.theta - c.pose_before.theta)}});
  j["loop_closure"]["closures"] = closures;
  // max: the filter's longest update; max_with_loop_closure: with its loop search, optimisation and rebase.
  j["update_ms"] = {{"mean", 1e3 * mean_update_s}, {"max", 1e3 * s.max_update_s},
                    {"max_with_loop_closure", 1e3 * pipeline_.max_update_s()}};
  j["memory"] = {{"peak_rss_bytes", peak_rss_bytes()},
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
  j["memory_budget"] = {{"budget_bytes", config_.memory_budget_bytes},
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
  for (size_t i = 0; i < s.memory_trace.size() && i < rss_trace_.size(); ++i)
    rss_updates.push_back(s.memory_trace[i].update);
  j["rss_trace"] = {{"update", rss_updates}, {"rss_bytes", rss_trace_}};
  if (publisher_) {
    nlohmann::json channels = nlohmann::json::object();
    size_t bytes = 0;
    for (const auto& [name, t] : publisher_->traffic()) {
      channels[name] = {{"messages", t.messages}, {"bytes", t.bytes}, {"max_message_bytes", t.max_bytes}};
      bytes += t.bytes;
    }
    j["lcm"] = {{"channels", channels}, {"bytes", bytes}, {"map_versions", publisher_->map_version()}};
  }
  // null, or where the run stopped for want of memory (the outputs end there).
  j["out_of_memory"] = out_of_memory_.empty() ? nlohmann::json() : nlohmann::json(out_of_memory_);
  j["map_written"] = map_written_;  // false: rendering it ran out of memory
  // Which save this set of files is: periodic ones (--save-every) are not final.
  j["save"] = {{"count", saves_}, {"final", final_}, {"at_scan", pipeline_.filter().stats().scans}};
  j["config"] = config_to_json(config_);
  return j;
}

void MappingSession::write_outputs(const std::string& out_dir, const nlohmann::json& source_summary) {
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path dir(out_dir);
  ++saves_;
  // Every file goes through io_detail::write_whole_file (write_trajectory and
  // write_map too): written whole, synced and renamed into place, so the
  // folder never holds a truncated file. summary.json goes last: it names the
  // save the others belong to.
  write_trajectory((dir / "trajectory.txt").string(), pipeline_.filter().best_trajectory());
  // Rendering makes the run's largest allocations: if it runs out of memory,
  // summary.json is still written, and the error says what was.
  map_written_ = true;
  try {
    last_map_ = pipeline_.filter().best_map();
    write_map(out_dir, "map", last_map_);
  } catch (const std::bad_alloc&) {
    map_written_ = false;  // the map files are the previous save's, if any
    last_map_ = MapImage{};
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // The log path and the reader's messages may be any bytes, not UTF-8
  // (a Latin-1 file name): dump() replaces invalid sequences with U+FFFD.
  const std::string summary =
      summary_json(source_summary, wall_s).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  io_detail::write_whole_file((dir / "summary.json").string(), summary + "\n");
  last_save_ = std::chrono::steady_clock::now();
}

bool MappingSession::save_due(double every_s) const {
  return every_s > 0.0 && pipeline_.filter().stats().scans > 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - last_save_).count() >= every_s;
}

bool MappingSession::save(const std::string& out_dir, const nlohmann::json& source_summary) {
  try {
    write_outputs(out_dir, source_summary);
    last_map_ = MapImage{};  // kept only for the final publish
    return true;
  } catch (const std::exception& e) {
    // A periodic save that fails (disk full, out of memory) must not end the
    // run: the next one, or the final one, tries again.
    last_save_ = std::chrono::steady_clock::now();
    std::fprintf(stderr, "warning: periodic save to %s failed: %s; mapping goes on\n", out_dir.c_str(), e.what());
    return false;
  }
}

void MappingSession::finish(const std::string& out_dir, const nlohmann::json& source_summary,
                            NodeCounters counters) {
  if (pipeline_.filter().stats().scans == 0) {
    // Say why: lines the reader skipped (warned about above, counted in the
    // source's summary) or scans the filter refused (scan_input_problem).
    std::string why;
    if (source_summary.contains("skipped_lines") && source_summary["skipped_lines"].get<size_t>() > 0)
      why += std::to_string(source_summary["skipped_lines"].get<size_t>()) + " malformed lines skipped";
    if (pipeline_.filter().stats().rejected_invalid > 0)
      why += (why.empty() ? "" : ", ") + std::to_string(pipeline_.filter().stats().rejected_invalid) +
             " scans beyond the filter's input limits";
    throw std::runtime_error(source_ + ": no usable laser scans" + (why.empty() ? "" : " (" + why + ")"));
  }
  if (pipeline_.filter().stats().over_budget_with_one_particle)
    std::fprintf(stderr, "warning: the memory budget is too small even for one particle; "
                         "ran with one particle over budget\n");
  // Not an error (a robot may see nothing for a while), but a whole run without
  // a single hit is almost always a sensor or configuration problem. A warning:
  // printed under --quiet too.
  if (pipeline_.filter().stats().beams_hit == 0)
    std::fprintf(stderr,
                 "warning: no reading of the %zu scans was a hit (every one invalid, at or beyond "
                 "max_range_m = %g m, or beyond usable_range_m = %g m): the map is empty\n",
                 pipeline_.filter().stats().scans, config_.max_range_m, config_.usable_range_m);
  // max_odometry_jump_m below the robot's normal step between scans makes
  // every such step "a jump" (taken as no motion): the run goes on with the
  // particles standing still. Many jumps are almost always that mistake.
  const FilterStats& fs = pipeline_.filter().stats();
  if (fs.odometry_jumps > 3 && fs.odometry_jumps * 100 > fs.scans)
    std::fprintf(stderr,
                 "warning: %zu of the %zu scans came after an odometry step longer than "
                 "max_odometry_jump_m = %g m, each taken as a discontinuity (no motion); if the "
                 "robot moves that far between scans, raise max_odometry_jump_m\n",
                 fs.odometry_jumps, fs.scans, config_.max_odometry_jump_m);
  // The path refinement (SlamPipeline::finish) before the last save: the
  // final trajectory and map are the refined ones, the periodic saves not.
  if (out_of_memory_.empty()) {
    try {
      pipeline_.finish();
    } catch (const std::bad_alloc&) {
      // rebase() allocates everything before it changes a particle: the path
      // is that of the rounds done so far, and the outputs are written from it.
      refinement_out_of_memory_ = true;
      std::fprintf(stderr, "warning: out of memory in the path refinement after %zu of %d rounds; "
                           "the outputs are those of the rounds done\n",
                   pipeline_.refinement().rounds.size(), config_.refine_rounds);
      release_free_memory();
    }
  }
  final_ = true;
  write_outputs(out_dir, source_summary);
  if (publisher_ && map_written_) {
    try {
      publisher_->finish(pipeline_.filter(), last_map_, with_rss(counters));
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "warning: out of memory publishing the final map; the files are written\n");
    }
  }
  last_map_ = MapImage{};
  if (!map_written_) {
    char need[64];
    std::snprintf(need, sizeof need, "about %.0f MiB", static_cast<double>(pipeline_.filter().map_reserve_bytes()) / 1048576.0);
    throw std::runtime_error(std::string("out of memory rendering the map (") + need +
                             "); wrote trajectory.txt and summary.json to " + out_dir +
                             (out_of_memory_.empty() ? "" : "; the run itself stopped at " + out_of_memory_));
  }
  if (!out_of_memory_.empty())
    throw std::runtime_error("out of memory at " + out_of_memory_ + "; wrote the map, trajectory and summary of the scans before it to " +
                             out_dir + ". Lower --particles, or let --memory-budget (or --board) cap them");
}

void MappingSession::print_outcome(const std::string& out_dir) const {
  const FilterStats& s = pipeline_.filter().stats();
  std::printf("%zu scans, %zu updates, %zu resamplings (%.2f ms per update), %zu particles at the end\n",
              s.scans, s.updates, s.resamplings,
              s.updates ? 1e3 * s.total_update_s / static_cast<double>(s.updates) : 0.0,
              pipeline_.filter().particles().size());
  std::printf("wrote %s/{map.pgm,map.yaml,map.png,trajectory.txt,summary.json}\n", out_dir.c_str());
}

}  // namespace rbpf
