// rbpf-slam map LOG --out DIR: run the filter over a CARMEN log and write
// map.pgm/.yaml/.png, trajectory.txt and summary.json; with --publish, stream
// the map, pose, particles and status over LCM as it goes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include "app/commands/commands.h"
#include "app/mapping_session.h"
#include "app/progress.h"
#include "app/options/slam_options.h"
#include "core/common/stopwatch.h"
#include "core/odometry/log_time_offset.h"
#include "io/log/carmen_reader.h"

namespace rbpf {
namespace {

struct MapArgs {
  std::string log, out_dir;
  SlamOptions slam;
  PublishOptions publish_options;
  bool strict = false, publish = false, realtime = false;
  double save_every_s = 0.0;
};

// What the reader counted, for summary.json's "scans".
nlohmann::json source_summary(const CarmenReaderStats& rs) {
  nlohmann::json scans = {{"read", rs.laser_scans}, {"skipped_lines", rs.malformed},
                          {"ignored_lines", rs.ignored}, {"odometry_lines", rs.odometry}};
  if (!rs.stream_error.empty()) scans["stream_error"] = rs.stream_error;
  return scans;
}

nlohmann::json estimate_json(const TimeOffsetEstimate& e) {
  nlohmann::json j = {{"valid", e.valid}, {"pairs", e.pairs}};
  if (e.valid) {
    j["offset_s"] = e.offset_s;
    j["uncertainty_s"] = std::isfinite(e.uncertainty_s) ? nlohmann::json(e.uncertainty_s) : nlohmann::json();
  }
  return j;
}

// summary.json's "laser_time_offset": what was given, estimated and applied.
nlohmann::json time_offset_json(const LogTimeOffsetParams& p, const LogTimeOffsetReport& r) {
  nlohmann::json j = {{"given_s", p.laser_time_offset_s}, {"fit", p.fit},
                      {"estimate", estimate_json(r.estimate)}, {"decided", r.decided},
                      {"applied", r.applied}, {"applied_s", r.applied_s}};
  if (r.decided) j["at_decision"] = estimate_json(r.at_decision);
  if (r.applied) j["applied_from_s"] = r.applied_from_s;
  return j;
}

void run_map(const MapArgs& a) {
  const SlamConfig config = build_config(a.slam);
  CarmenReaderOptions ro;
  ro.strict = a.strict;
  size_t warnings = 0;
  ro.on_warning = [&](const std::string& w) {
    if (warnings++ < 20) std::fprintf(stderr, "warning: %s (line skipped)\n", w.c_str());
    else if (warnings == 21) std::fprintf(stderr, "warning: more malformed lines; counting only\n");
  };
  CarmenReader reader(a.log, ro);
  prepare_output_dir(a.out_dir);
  std::unique_ptr<SlamPublisher> publisher;
  if (a.publish) publisher = std::make_unique<SlamPublisher>(a.publish_options);
  MappingSession session(config, std::move(publisher), a.log);
  if (!a.slam.quiet)
    std::printf("mapping %s: %d particles, %d threads, seed %llu%s\n", a.log.c_str(), config.particles,
                session.filter().threads(), static_cast<unsigned long long>(config.seed),
                a.publish ? (a.realtime ? ", publishing at the log's pace" : ", publishing") : "");

  const LogTimeOffsetParams offset_params = log_time_offset_params(config);
  LogTimeOffset offset(offset_params);
  // Feeds the scans the offset has ready to the filter; false when the
  // filter ran out of memory (finish() writes what there is).
  auto feed_ready = [&]() {
    LaserScan ready;
    while (offset.pop(ready)) {
      NodeCounters counters;
      counters.scans_received = static_cast<int64_t>(reader.stats().laser_scans);
      counters.messages_rejected = static_cast<int64_t>(reader.stats().malformed);
      const size_t updates_before = session.filter().stats().updates;
      if (!session.process(ready, counters)) return false;
      if (session.filter().stats().updates > updates_before) {
        const ParticleFilter& f = session.filter();
        const bool was_applied = offset.report().applied;
        offset.report_update(ready.timestamp_s, f.particles()[f.best_index()].pose);
        if (!was_applied && offset.report().applied && !a.slam.quiet)
          std::printf("\nlaser time offset: the odometry of each scan's stamp %+.3f s from here on "
                      "(fitted over %zu update pairs, uncertainty %.3f s)\n",
                      offset.report().applied_s, offset.report().at_decision.pairs,
                      offset.report().at_decision.uncertainty_s);
      }
      if (session.save_due(a.save_every_s)) {
        session.set_laser_time_offset(time_offset_json(offset_params, offset.report()));
        session.save(a.out_dir, source_summary(reader.stats()));
      }
    }
    return true;
  };

  Progress progress("map");
  LaserScan scan;
  bool first = true, out_of_memory = false;
  double log_t0 = 0.0;
  const Stopwatch wall;
  while (reader.next_scan(scan)) {
    if (a.realtime) {  // wait until the scan's time, relative to the first scan
      if (first) log_t0 = scan.timestamp_s;
      const double due_s = scan.timestamp_s - log_t0;
      if (due_s > 0.0) std::this_thread::sleep_until(wall.started() + std::chrono::duration<double>(due_s));
    }
    first = false;
    offset.push(scan);
    if (!feed_ready()) {
      out_of_memory = true;
      break;
    }
    progress.update(reader.progress(), session.filter().stats().scans, session.filter().stats().updates);
  }
  offset.finish();
  if (!out_of_memory) feed_ready();
  session.set_laser_time_offset(time_offset_json(offset_params, offset.report()));
  progress.finish();
  const CarmenReaderStats& rs = reader.stats();
  if (!rs.stream_error.empty())
    std::fprintf(stderr, "warning: %s; mapped the %zu scans read before it\n", rs.stream_error.c_str(),
                 rs.laser_scans);
  const nlohmann::json scans = source_summary(rs);
  NodeCounters counters;
  counters.scans_received = static_cast<int64_t>(rs.laser_scans);
  counters.messages_rejected = static_cast<int64_t>(rs.malformed);
  session.finish(a.out_dir, scans, counters);

  if (!a.slam.quiet) session.print_outcome(a.out_dir);
}

}  // namespace

void add_map_command(CLI::App& app) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* cmd = app.add_subcommand("map", "build a map from a CARMEN log (.clf or .clf.gz)");
  cmd->add_option("log", args->log, "CARMEN log")->required();
  cmd->add_option("--out", args->out_dir, "output directory")->required();
  add_slam_options(cmd, args->slam);
  cmd->add_flag("--strict", args->strict, "stop at the first malformed log line");
  add_save_every_option(cmd, args->save_every_s);
  cmd->add_flag("--publish", args->publish, "stream map, pose, particles and status over LCM");
  cmd->add_flag("--realtime", args->realtime, "with --publish: play the log at its own pace")
      ->needs("--publish");
  add_publish_options(cmd, args->publish_options);
  cmd->callback([args] { run_map(*args); });
}

}  // namespace rbpf
