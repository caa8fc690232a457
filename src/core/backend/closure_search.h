// ClosureSearch: where the best particle's path comes back to a place it
// mapped long ago, found by one wide correlative match of its recent scans on
// the scans of the earlier nodes near it (docs/design/back-end.md, "The
// loop-closing back-end", "Closure search").
//
// For the current node (the last of the path):
//   candidates  nodes at least loop_min_travel_m of travel back whose pose
//               lies within the window of the current pose; the window grows
//               with the travel since the node (the drift that can have built
//               up): loop_window_base_m + loop_window_per_m x travel, at most
//               loop_max_window_m (the angle alike, loop_angle_*);
//   reference   the scans of the loop_max_reference_nodes nearest candidates
//               (by distance, ties in path order), in the world, as a
//               CorrelationGrid;
//   query       the scans of the last loop_query_travel_m (one scan in a
//               corridor constrains little), in the current node's frame;
//   search      CorrelativeMatcher over the widest candidate window, scored
//               against loop_min_score and loop_uniqueness_ratio (rivals more
//               than loop_exclusion_m away), at most loop_max_evaluations
//               point lookups;
//   refinement  a unique match climbed to its sub-cell optimum by the filter's
//               own matcher on an endpoint map of the reference;
//   anchor      the candidate nearest to where the match puts the robot: the
//               constraint is tied to it.
//
// "No match" is a normal result, with its reason. Nothing more: whether a
// search is due, whether a closure is taken, the graph, are LoopCloser's.
//
// Pure and deterministic: the result depends on the path and the config alone.
#pragma once

#include <vector>

#include "core/common/pose.h"
#include "core/matching/scan_matcher.h"
#include "core/backend/loop_closure_options.h"
#include "core/map/map_options.h"
#include "core/map/scan_points.h"
#include "core/matching/scan_matcher_options.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {

enum class ClosureOutcome {
  kNoCandidates,  // no earlier node in a window: no search was made
  kCapped,        // the search stopped at loop_max_evaluations: nothing taken
  kBelowScore,    // nothing scored loop_min_score (an empty query included)
  kAmbiguous,     // the best has a rival within loop_uniqueness_ratio
  kFound,         // a unique match
};

struct ClosureCandidate {
  ClosureOutcome outcome = ClosureOutcome::kNoCandidates;
  // Set for kAmbiguous and kFound only:
  int anchor = 0;             // index in the path of the node the constraint is tied to
  Pose2 measured;             // between(anchor pose, the current node's matched pose)
  double score = 0.0;         // the best's score, in [loop_min_score, 1]
  double second_score = 0.0;  // the rival's (kAmbiguous); 0 for kFound

  bool searched() const { return outcome != ClosureOutcome::kNoCandidates; }
  bool matched() const { return outcome == ClosureOutcome::kAmbiguous || outcome == ClosureOutcome::kFound; }
};

// travel[u]: the distance driven along `path` from its root to path[u]
// (the sum of the straight steps between consecutive nodes).
std::vector<double> path_travel_m(const std::vector<const TrajectoryNode*>& path);

class ClosureSearch {
 public:
  // The options must be valid (SlamConfig::validate()); `sensor`, `map` and
  // `matcher` those the filter runs with (its scans' points are made again,
  // and a unique match is refined by its climb).
  ClosureSearch(const LoopClosureOptions& config, const SensorOptions& sensor, const MapOptions& map,
                const ScanMatcherOptions& matcher);

  // `path`: the best particle's lineage, root first, the current node last,
  // every node with its scan; not empty. `travel`: path_travel_m(path).
  ClosureCandidate find(const std::vector<const TrajectoryNode*>& path, const std::vector<double>& travel) const;

 private:
  LoopClosureOptions config_;
  SensorOptions sensor_;
  MapOptions map_;
  ScanMatcher matcher_;
};

}  // namespace rbpf
