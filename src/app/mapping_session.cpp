#include "app/mapping_session.h"

#include <cstdio>
#include <filesystem>
#include <new>
#include <stdexcept>

#include "app/options/config_fields.h"
#include "app/resource_usage.h"
#include "app/run_summary.h"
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
  counters.health = health();
  return counters;
}

HealthReport MappingSession::health() const {
  HealthInputs in = health_inputs(pipeline_.filter().stats(), pipeline_.loop_closer().stats());
  in.tracker_scans = pipeline_.tracker().stats().scans;
  in.tracker_corrections = pipeline_.tracker().stats().disagreements;
  return assess_health(in);
}

bool MappingSession::process(const LaserScan& scan, NodeCounters counters) {
  if (!out_of_memory_.empty()) throw std::logic_error("MappingSession::process after running out of memory");
  ++scans_offered_;
  try {
    process_scan(scan, counters);
  } catch (const std::bad_alloc&) {
    // In the tracker, the filter's update, or in what follows it here (the publisher
    // renders the best map). Nothing in this handler allocates; what the
    // other particles held makes room for rendering the best one's map in
    // finish().
    char what[kOutOfMemoryTextBytes];
    std::snprintf(what, sizeof what, "scan %zu (%zu particles, RSS %.0f MiB)", scans_offered_,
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

RunSummary MappingSession::run_summary(const nlohmann::json& source_summary, double wall_s) const {
  const ParticleFilter& filter = pipeline_.filter();
  RunSummary r;
  r.log = source_;
  r.source_summary = source_summary;
  r.filter = filter.stats();
  r.memory = filter.memory();
  r.particles_requested = config_.particles;
  r.particles_final = filter.particles().size();
  r.threads = filter.threads();
  r.seed = config_.seed;
  r.memory_budget_bytes = config_.memory_budget_bytes;
  r.max_update_with_loop_closure_s = pipeline_.max_update_s();
  r.tracker_enabled = config_.scan_tracker;
  r.tracker_corrects_odometry = config_.tracker_corrects_odometry;
  r.tracker = pipeline_.tracker().stats();
  r.loop_closure_enabled = config_.loop_closure;
  r.loop = pipeline_.loop_closer().stats();
  r.closures = pipeline_.loop_closer().closures();
  r.refine_rounds_asked = config_.refine_rounds;
  r.refinement = pipeline_.refinement();
  r.refinement_out_of_memory = refinement_out_of_memory_;
  r.wall_s = wall_s;
  r.peak_rss_bytes = peak_rss_bytes();
  r.rss_trace = rss_trace_;
  if (publisher_) {
    r.published = true;
    r.lcm_traffic = publisher_->traffic();
    r.lcm_map_versions = publisher_->map_version();
  }
  r.out_of_memory = out_of_memory_;
  r.map_written = map_written_;
  r.saves = saves_;
  r.final_save = final_;
  r.config = config_to_json(config_);
  r.laser_time_offset = laser_time_offset_;
  r.health = health();
  return r;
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
  const double wall_s = run_watch_.seconds();
  // The log path and the reader's messages may be any bytes, not UTF-8
  // (a Latin-1 file name): dump() replaces invalid sequences with U+FFFD.
  const std::string summary =
      run_summary_json(run_summary(source_summary, wall_s)).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  io_detail::write_whole_file((dir / "summary.json").string(), summary + "\n");
  since_save_.restart();
}

bool MappingSession::save_due(double every_s) const {
  return every_s > 0.0 && pipeline_.filter().stats().scans > 0 &&
         since_save_.seconds() >= every_s;
}

bool MappingSession::save(const std::string& out_dir, const nlohmann::json& source_summary) {
  try {
    write_outputs(out_dir, source_summary);
    last_map_ = MapImage{};  // kept only for the final publish
    return true;
  } catch (const std::exception& e) {
    // A periodic save that fails (disk full, out of memory) must not end the
    // run: the next one, or the final one, tries again.
    since_save_.restart();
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
  // A warning, printed under --quiet too: the files are written, but a user
  // should not take the map for right.
  const HealthReport h = health();
  if (h.verdict != HealthVerdict::kOk) {
    std::fprintf(stderr, "warning: the run looks %s%s (summary.json \"health\"):\n", health_verdict_name(h.verdict),
                 h.verdict == HealthVerdict::kLost ? ": the map is probably broken"
                                                   : ": check the map before trusting it");
    for (const std::string& reason : h.reasons) std::fprintf(stderr, "  - %s\n", reason.c_str());
  }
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
