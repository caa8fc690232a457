// SlamPipeline: what `map` and `live` drive, one scan at a time: with
// scan_tracker, the per-scan tracker (ScanTracker), whose corrected odometry
// the filter takes in place of the scan's; the particle filter (the local
// estimate) and, after each of its updates, the loop-closing
// back-end (LoopCloser), whose corrections the filter goes on from
// (ParticleFilter::rebase); at the end of the run, the path refinement
// (path_refinement.h). No I/O, no printing: the app layer turns what it
// reports into files and messages.
#pragma once

#include <vector>

#include "core/backend/loop_closer.h"
#include "core/backend/path_refinement.h"
#include "core/filter/particle_filter.h"
#include "core/odometry/scan_tracker.h"
#include "core/slam_config.h"

namespace rbpf {

class SlamPipeline {
 public:
  // `config` must be valid (SlamConfig::validate()).
  explicit SlamPipeline(const SlamConfig& config);

  // Feeds one scan (ParticleFilter::process); after an update, with
  // loop_closure on, searches for a closure and applies an accepted one.
  // Returns true when the scan caused a filter update. Throws what the filter
  // throws (std::bad_alloc leaves it read-only, as ParticleFilter says).
  bool process(const LaserScan& scan);
  // The end of the run: with loop_closure, the back-end's last correction
  // (LoopCloser::final_correction, a rebase when it moves the path); then
  // refine_rounds rounds of the path refinement on the best path, each
  // followed by a rebase on the refined poses, so that the trajectory and the
  // map are the refined ones. Once; a no-op after that, with
  // refine_rounds = 0, or when the filter has failed() or holds no path.
  // std::bad_alloc leaves the filter failed(), as rebase() says.
  void finish();
  const RefinementStats& refinement() const { return refinement_; }
  // Whether the latest update moved the path by a loop closure.
  bool corrected() const { return corrected_; }
  // The longest update: the filter's, its loop search, optimisation and rebase together [s].
  double max_update_s() const { return max_update_s_; }

  const ParticleFilter& filter() const { return filter_; }
  ParticleFilter& filter() { return filter_; }
  const LoopCloser& loop_closer() const { return loops_; }
  const ScanTracker& tracker() const { return tracker_; }
  // Closures found since the last call (accepted or rejected), for publishing.
  std::vector<LoopClosure> take_new_closures() { return loops_.take_new_closures(); }

 private:
  SlamConfig config_;
  ParticleFilter filter_;
  ScanTracker tracker_;
  LoopCloser loops_;
  bool corrected_ = false;
  double max_update_s_ = 0.0;
  bool finished_ = false;
  RefinementStats refinement_;
};

}  // namespace rbpf
