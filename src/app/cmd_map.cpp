// rbpf-slam map LOG --out DIR: run the filter over a CARMEN log and write
// map.pgm/.yaml/.png, trajectory.txt and summary.json.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/board_profile.h"
#include "app/byte_size.h"
#include "app/config_fields.h"
#include "app/progress.h"
#include "app/resource_usage.h"
#include "core/particle_filter.h"
#include "io/carmen_reader.h"
#include "io/map_writer.h"
#include "io/trajectory_io.h"

namespace rbpf {
namespace {

struct MapArgs {
  std::string log, out_dir, config_file, board;
  std::vector<std::string> assignments;
  int particles = -1, threads = -1;
  std::string memory_budget;
  int64_t seed = -1;
  bool strict = false, quiet = false;
};

SlamConfig build_config(const MapArgs& a) {
  SlamConfig c;  // defaults <- config file <- board profile <- command line
  if (!a.config_file.empty()) apply_config_file(a.config_file, c);
  if (!a.board.empty()) {
    const BoardProfile board = load_board_profile(a.board, find_board_dir());
    apply_board_profile(board, c);
    if (!a.quiet) std::printf("%s\n", describe_board_profile(board).c_str());
  }
  for (const std::string& s : a.assignments) apply_config_assignment(s, c);
  if (a.particles >= 0) c.particles = a.particles;
  if (a.threads >= 0) c.threads = a.threads;
  if (a.seed >= 0) c.seed = static_cast<uint64_t>(a.seed);
  if (!a.memory_budget.empty()) c.memory_budget_bytes = parse_byte_size(a.memory_budget);
  const std::vector<std::string> errors = c.validate();
  if (!errors.empty()) {
    std::string msg = "invalid configuration:";
    for (const std::string& e : errors) msg += "\n  " + e;
    throw std::runtime_error(msg);
  }
  return c;
}

nlohmann::json summary_json(const MapArgs& a, const SlamConfig& c, const ParticleFilter& f,
                            const CarmenReaderStats& rs, double wall_s) {
  const FilterStats& s = f.stats();
  const FilterMemory m = f.memory();
  const size_t proc_updates = s.updates > 1 ? s.updates - 1 : 0;  // first scan only initialises
  const double mean_update_s = proc_updates ? s.total_update_s / static_cast<double>(s.updates) : 0.0;
  nlohmann::json j;
  j["log"] = a.log;
  j["scans"] = {{"read", rs.laser_scans}, {"processed", s.updates},
                {"skipped_lines", rs.malformed}, {"ignored_lines", rs.ignored},
                {"odometry_lines", rs.odometry}};
  if (!rs.stream_error.empty()) j["scans"]["stream_error"] = rs.stream_error;
  j["scans"]["rejected_invalid"] = s.rejected_invalid;
  j["scans"]["time_backwards"] = s.time_backwards;
  j["scans"]["odometry_jumps"] = s.odometry_jumps;
  j["filter"] = {{"updates", s.updates},         {"resamplings", s.resamplings},
                 {"unmatched", s.unmatched},     {"last_neff", s.last_neff},
                 {"particles_requested", c.particles},
                 {"particles_final", f.particles().size()}, {"threads", f.threads()},
                 {"seed", c.seed}};
  j["time_s"] = {{"total", wall_s},
                 {"updates", s.total_update_s},
                 {"motion", s.phases.motion_s},
                 {"matching", s.phases.matching_s},
                 {"weighting", s.phases.weighting_s},
                 {"resampling", s.phases.resampling_s},
                 {"map_update", s.phases.map_update_s}};
  j["update_ms"] = {{"mean", 1e3 * mean_update_s}, {"max", 1e3 * s.max_update_s}};
  j["memory"] = {{"peak_rss_bytes", peak_rss_bytes()},
                 {"filter_bytes", m.total_bytes()},
                 {"unique_tiles", m.unique_tiles},
                 {"tile_bytes", m.tile_bytes},
                 {"tile_index_bytes", m.tile_index_bytes},
                 {"trajectory_nodes", m.trajectory_nodes},
                 {"trajectory_bytes", m.trajectory_bytes}};
  nlohmann::json changes = nlohmann::json::array();
  for (const ParticleCountChange& e : s.particle_changes)
    changes.push_back({{"update", e.update}, {"from", e.from}, {"to", e.to},
                       {"held_bytes", e.held_bytes}});
  j["memory_budget"] = {{"budget_bytes", c.memory_budget_bytes},
                        {"particle_changes", changes},
                        {"over_budget_with_one_particle", s.over_budget_with_one_particle}};
  nlohmann::json trace = nlohmann::json::array();
  for (const MemorySample& m_s : s.memory_trace)
    trace.push_back({m_s.update, m_s.particles, m_s.filter_bytes});
  j["memory_trace"] = {{"columns", {"update", "particles", "filter_bytes"}}, {"rows", trace}};
  j["config"] = config_to_json(c);
  return j;
}

void run_map(const MapArgs& a) {
  const SlamConfig config = build_config(a);
  std::filesystem::create_directories(a.out_dir);
  const auto t0 = std::chrono::steady_clock::now();

  CarmenReaderOptions ro;
  ro.strict = a.strict;
  size_t warnings = 0;
  ro.on_warning = [&](const std::string& w) {
    if (warnings++ < 20) std::fprintf(stderr, "warning: %s (line skipped)\n", w.c_str());
    else if (warnings == 21) std::fprintf(stderr, "warning: more malformed lines; counting only\n");
  };
  CarmenReader reader(a.log, ro);
  ParticleFilter filter(config);
  if (!a.quiet)
    std::printf("mapping %s: %d particles, %d threads, seed %llu\n", a.log.c_str(),
                config.particles, filter.threads(), static_cast<unsigned long long>(config.seed));
  Progress progress("map");
  LaserScan scan;
  size_t changes_reported = 0, changes_seen = 0;
  while (reader.next_scan(scan)) {
    filter.process(scan);
    const auto& changes = filter.stats().particle_changes;
    if (changes.size() > changes_seen) {
      changes_seen = changes.size();
      if (changes.back().to < changes.back().from) release_free_memory();
    }
    if (changes_reported == 0 && !changes.empty()) {
      progress.finish();
      std::fprintf(stderr,
                   "memory budget: %.0f MiB held, lowering particles from %d to %d "
                   "(further changes are listed in summary.json)\n",
                   changes[0].held_bytes / 1048576.0, changes[0].from, changes[0].to);
      changes_reported = 1;
    }
    progress.update(reader.progress(), filter.stats().scans, filter.stats().updates);
  }
  progress.finish();
  if (!reader.stats().stream_error.empty())
    std::fprintf(stderr, "warning: %s; mapped the %zu scans read before it\n",
                 reader.stats().stream_error.c_str(), reader.stats().laser_scans);
  if (filter.stats().over_budget_with_one_particle)
    std::fprintf(stderr, "warning: the memory budget is too small even for one particle; "
                         "ran with one particle over budget\n");
  if (filter.stats().scans == 0) throw std::runtime_error(a.log + ": no laser scans in the log");

  const std::filesystem::path dir(a.out_dir);
  write_trajectory((dir / "trajectory.txt").string(), filter.best_trajectory());
  write_map(a.out_dir, "map", filter.best_map());
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json summary = summary_json(a, config, filter, reader.stats(), wall_s);
  std::ofstream out(dir / "summary.json");
  if (!(out << summary.dump(2) << "\n"))
    throw std::runtime_error("cannot write " + (dir / "summary.json").string());
  if (!a.quiet) {
    std::printf("%zu scans, %zu updates, %zu resamplings in %.1f s (%.2f ms per update), "
                "%zu particles at the end\n",
                filter.stats().scans, filter.stats().updates, filter.stats().resamplings, wall_s,
                summary["update_ms"]["mean"].get<double>(), filter.particles().size());
    std::printf("wrote %s/{map.pgm,map.yaml,map.png,trajectory.txt,summary.json}\n",
                a.out_dir.c_str());
  }
}

}  // namespace

void add_map_command(CLI::App& app) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* cmd = app.add_subcommand("map", "build a map from a CARMEN log (.clf or .clf.gz)");
  cmd->add_option("log", args->log, "CARMEN log")->required();
  cmd->add_option("--out", args->out_dir, "output directory")->required();
  cmd->add_option("--particles", args->particles, "number of particles (default 30)");
  cmd->add_option("--threads", args->threads, "worker threads (default: all cores)");
  cmd->add_option("--seed", args->seed, "run seed (default 0)");
  cmd->add_option("--memory-budget", args->memory_budget,
                  "cap the particles to fit, e.g. 1GiB, 512MiB (default: none)");
  cmd->add_option("--config", args->config_file, "JSON file of parameters");
  cmd->add_option("--board", args->board,
                  "board profile: odroid-x2, eeepc-1015, raspberry-pi-4 or a JSON file");
  cmd->add_option("--set", args->assignments, "set a parameter, e.g. --set sigma=0.05");
  cmd->add_flag("--strict", args->strict, "stop at the first malformed log line");
  cmd->add_flag("--quiet", args->quiet, "print nothing but warnings and errors");
  cmd->callback([args] { run_map(*args); });
}

}  // namespace rbpf
