// PathRefinement: at the end of a run, every update's scan matched once more,
// against the map of the whole path, from its pose.
//
// Why: the filter matched each scan against its map as it was then, built
// from the scans before it; the finished map also holds every later visit of
// the place. A scan pulled onto it agrees with the scans before and after it,
// not only with those before (a smoother's step after the filter's forward
// pass, as the final optimisation of graph-based systems is). Measured on the
// three logs, seeds 0-4 (docs/LOOP-CLOSURE.md, section 8): every log and seed
// gains, most in the first few rounds.
//
// One round: each node's scan climbs (ScanMatcher::match, the filter's
// matcher and parameters) from the node's pose on `map`; the caller then
// rebuilds the map from the moved poses (ParticleFilter::rebase) for the next
// round. A climb that scores no better than its start keeps the pose, as the
// matcher does. The nodes are independent: parallel, and the same for any
// thread count.
#pragma once

#include <vector>

#include "core/grid_map.h"
#include "core/pose.h"
#include "core/scan_matcher.h"
#include "core/slam_config.h"
#include "core/trajectory_tree.h"

namespace rbpf {

struct RefinementRound {
  double mean_move_m = 0.0;    // mean translation of the nodes' poses
  double max_move_m = 0.0;
  double mean_turn_rad = 0.0;  // mean |rotation|
};

struct RefinementStats {
  std::vector<RefinementRound> rounds;
  double match_s = 0.0;    // the climbs
  double rebuild_s = 0.0;  // the maps rebuilt from the moved poses
};

// The pose of every node of `path` (a lineage, root first) after one climb of
// its scan on `map`. `config` must be valid; its scan-point settings make the
// scans' points as the filter made them. `round` gets the moves.
std::vector<Pose2> refine_path_once(const std::vector<const TrajectoryNode*>& path, const GridMap& map,
                                    const SlamConfig& config, int num_threads, RefinementRound* round);

}  // namespace rbpf
