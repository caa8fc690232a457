// Particle: one hypothesis of the Rao-Blackwellized filter, a pose x_t^(i),
// the map m^(i) built along its path, its importance weight and the node of
// its path in the TrajectoryTree.
#pragma once

#include <memory>

#include "core/map/grid_map.h"
#include "core/common/memory_counter.h"
#include "core/common/pose.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {

struct Particle {
  Pose2 pose;
  GridMap map;
  double log_weight = 0.0;              // Σ log p(z|x) since the last resampling
  double lineage_log_likelihood = 0.0;  // Σ log p(z|x) over the whole path
  std::shared_ptr<const TrajectoryNode> node;

  Particle(double delta_m, MemoryCounter* tile_counter, MemoryCounter* block_counter)
      : map(delta_m, tile_counter, block_counter) {}
};

}  // namespace rbpf
