// RunSummary: what summary.json says of a run, and the file's schema.
//
// MappingSession fills a RunSummary from the pipeline at each save; its
// members are copies of the pipeline's counters, so the JSON depends on
// nothing but them. run_summary_json() lays them out under the top-level
// keys log, scans (the source's counts, with the filter's added), filter,
// time_s, tracker, loop_closure, refinement, update_ms, memory, memory_budget,
// memory_trace, rss_trace, lcm (only when published), out_of_memory,
// map_written, save, health (core/health.h: the verdict, its reasons and
// every check's numbers) and config.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/backend/loop_closer.h"
#include "core/backend/path_refinement.h"
#include "core/filter/memory_account.h"
#include "core/filter/particle_filter.h"
#include "core/odometry/scan_tracker.h"
#include "core/health.h"
#include "lcm/slam_publisher.h"

namespace rbpf {

struct RunSummary {
  std::string log;                // the source: a log's path, or the live source's name
  nlohmann::json source_summary;  // the source's own counts, the base of "scans"
  // The filter.
  FilterStats filter;
  FilterMemory memory;
  int particles_requested = 0;
  size_t particles_final = 0;
  int threads = 0;
  uint64_t seed = 0;
  uint64_t memory_budget_bytes = 0;
  double max_update_with_loop_closure_s = 0.0;  // the pipeline's longest update, back-end included
  // The per-scan tracker (scan_tracker).
  bool tracker_enabled = false;
  bool tracker_corrects_odometry = false;
  TrackerStats tracker;
  // The back-end.
  bool loop_closure_enabled = false;
  LoopStats loop;
  std::vector<LoopClosure> closures;
  int refine_rounds_asked = 0;
  RefinementStats refinement;
  bool refinement_out_of_memory = false;
  // Measured around the run.
  double wall_s = 0.0;
  size_t peak_rss_bytes = 0;
  std::vector<size_t> rss_trace;  // the RSS at the first memory-trace samples
  // The LCM publisher's traffic; written only when `published`.
  bool published = false;
  std::map<std::string, ChannelTraffic> lcm_traffic;
  int lcm_map_versions = 0;
  // The outcome and which save this is.
  std::string out_of_memory;  // empty: the run did not stop for want of memory
  bool map_written = false;
  size_t saves = 0;
  bool final_save = false;
  // Whether the run looks broken (assess_health of the counters above).
  HealthReport health;
  nlohmann::json config;  // the run's configuration (config_fields.h), as given
  // The source's laser-odometry time offset (`map`: LogTimeOffset), written
  // under "laser_time_offset" when not null.
  nlohmann::json laser_time_offset;
};

nlohmann::json run_summary_json(const RunSummary& run);
// summary.json's "health": {"verdict", "reasons", "checks": {name: {"count",
// "of", "share", "degraded_at", "lost_at" (null: never), "level"}}}.
nlohmann::json health_json(const HealthReport& health);

}  // namespace rbpf
