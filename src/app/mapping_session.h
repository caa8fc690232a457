// MappingSession: the pipeline (filter + loop closure) with what runs around it in `map` and `live`:
// the memory budget's messages, the RSS trace, the optional LCM publisher,
// and the output files (map, trajectory.txt, summary.json, whose schema is app/run_summary.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/run_summary.h"
#include "core/common/stopwatch.h"
#include "core/filter/particle_filter.h"
#include "core/slam_pipeline.h"
#include "core/slam_config.h"
#include "lcm/slam_publisher.h"

namespace rbpf {

// Makes DIR (and its parents) and checks that a file can be written in it,
// so that a bad --out fails before a run rather than losing it at the end.
// Throws std::runtime_error naming DIR and why.
void prepare_output_dir(const std::string& out_dir);

class MappingSession {
 public:
  // `publisher` may be null (nothing is published).
  MappingSession(const SlamConfig& config, std::unique_ptr<SlamPublisher> publisher, std::string source);

  // Feeds one scan to the filter; publishes after an update. `counters`
  // are the source's (received, dropped, rejected) for the status message.
  // Returns false when the filter ran out of memory (std::bad_alloc) on this
  // scan: the session then keeps only the best particle, finish() writes what
  // was mapped before this scan, and the caller must feed no more scans.
  bool process(const LaserScan& scan, NodeCounters counters = {});
  // Where the filter ran out of memory, if it did: "scan N (P particles,
  // RSS R MiB)"; empty otherwise.
  const std::string& out_of_memory() const { return out_of_memory_; }

  const ParticleFilter& filter() const { return pipeline_.filter(); }
  const SlamPipeline& pipeline() const { return pipeline_; }

  // Writes DIR/{map.pgm,map.yaml,map.png,trajectory.txt,summary.json} and
  // publishes the final map and status. `source_summary` goes into
  // summary.json under "scans" (the source's own counts), beside the
  // filter's. Throws if there was no scan at all; and, after writing what it
  // could, if the run ran out of memory (naming where) or rendering the map
  // did (trajectory.txt and summary.json are still written, with
  // "map_written": false).
  void finish(const std::string& out_dir, const nlohmann::json& source_summary, NodeCounters counters = {});

  // Periodic saves (--save-every): whether `every_s` seconds have passed since
  // the session began or last saved (never for every_s <= 0 or before a scan),
  // and the save itself: the same files as finish(), each written atomically
  // (io_detail::write_whole_file), summary.json last with "save": {"count",
  // "final": false}. After kill -9 or a power cut the folder holds the last
  // save's files, none truncated. A failed save is a warning, not an error:
  // returns false and the run goes on.
  bool save_due(double every_s) const;
  bool save(const std::string& out_dir, const nlohmann::json& source_summary);

  // What summary.json says under "laser_time_offset" from now on (the
  // source's offset; null: nothing).
  void set_laser_time_offset(nlohmann::json offset) { laser_time_offset_ = std::move(offset); }

  // Whether the run looks broken so far (core/health.h, from the pipeline's counters).
  HealthReport health() const;

  // Prints the filter's totals and the files finish() wrote, to stdout.
  void print_outcome(const std::string& out_dir) const;

 private:
  void process_scan(const LaserScan& scan, const NodeCounters& counters);
  // What summary.json says now (app/run_summary.h).
  RunSummary run_summary(const nlohmann::json& source_summary, double wall_s) const;
  // Writes the outputs (the map when it can be rendered); throws on a failed write.
  void write_outputs(const std::string& out_dir, const nlohmann::json& source_summary);
  NodeCounters with_rss(NodeCounters counters) const;

  SlamConfig config_;
  SlamPipeline pipeline_;
  std::unique_ptr<SlamPublisher> publisher_;
  std::string source_;
  Stopwatch run_watch_;  // since the session began
  size_t scans_offered_ = 0;  // process() calls: the scan an out-of-memory names
  size_t changes_seen_ = 0;
  size_t updates_seen_ = 0;
  std::vector<size_t> rss_trace_;  // RSS at each memory-trace sample
  static constexpr size_t kOutOfMemoryTextBytes = 128;
  std::string out_of_memory_;  // capacity reserved up front
  bool refinement_out_of_memory_ = false;
  bool map_written_ = false;
  size_t saves_ = 0;
  bool final_ = false;
  Stopwatch since_save_;  // since the session began or last saved
  nlohmann::json laser_time_offset_;
  MapImage last_map_;  // the map the last write rendered, for the final publish
};

}  // namespace rbpf
