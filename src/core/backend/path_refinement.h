// PathRefinement: at the end of a run, every update's scan matched once more,
// against a map of the whole path that does not hold that scan, from its pose.
//
// Why the whole path: the filter matched each scan against its map as it was
// then, built from the scans before it; the finished path also holds every
// later visit of the place. A scan pulled onto it agrees with the scans before
// and after it, not only with those before (a smoother's step after the
// filter's forward pass, as the final optimisation of graph-based systems is).
//
// Why without that scan: a map cell holds the mean of the endpoints that fell
// into it, the scan's own among them, so on a map built with it a scan is
// held where it already is and every correction is damped. The updates are
// split in two folds by the parity of their index along the path; each fold is
// matched on the map of the other one (its neighbours one update away, at most
// linear_update_m or angular_update_rad of travel, see the same walls)
// (docs/design/refinement.md, "The held-out folds").
//
// One round: each node's scan climbs (ScanMatcher::match, the filter's
// matcher and parameters) from the node's pose; the caller then rebuilds the
// filter's map from the moved poses (ParticleFilter::rebase) for the next
// round. A climb that scores no better than its start keeps the pose, as the
// matcher does. The folds' maps are built one after the other, from the poses
// at the start of the round, so the round holds one extra map at a time (as a
// rebase does). The nodes are independent: parallel, and the same for any
// thread count.
#pragma once

#include <vector>

#include "core/common/memory_counter.h"
#include "core/common/pose.h"
#include "core/map/map_options.h"
#include "core/map/scan_points.h"
#include "core/matching/scan_matcher_options.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {

// The only copy of the refinement's default.
struct PathRefinementOptions {
  // Rounds at the end of the run, the map rebuilt after each (0: off); each
  // round gains less than the one before (docs/design/refinement.md).
  int refine_rounds = 10;
};

struct RefinementRound {
  double mean_move_m = 0.0;    // mean translation of the nodes' poses
  double max_move_m = 0.0;
  double mean_turn_rad = 0.0;  // mean |rotation|
};

struct RefinementStats {
  std::vector<RefinementRound> rounds;
  double match_s = 0.0;    // the folds' maps and the climbs
  double rebuild_s = 0.0;  // the filter's maps rebuilt from the moved poses
};

// The pose of every node of `path` (a lineage, root first) after one climb of
// its scan on the map of the other fold's scans. The options must be valid and
// those the filter ran with: its scans' points are made again as it made them. The
// folds' map tiles and blocks are counted in `tiles` and `blocks` when given.
// `round` gets the moves.
std::vector<Pose2> refine_path_once(const std::vector<const TrajectoryNode*>& path, const SensorOptions& sensor,
                                    const MapOptions& map, const ScanMatcherOptions& matcher, int num_threads, RefinementRound* round, MemoryCounter* tiles = nullptr,
                                    MemoryCounter* blocks = nullptr);

}  // namespace rbpf
