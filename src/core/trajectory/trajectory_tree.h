// TrajectoryTree: the particles' paths x_{1:t}^(i) as a tree of shared nodes.
//
// Each update adds one node per particle, pointing at the node of the particle
// it came from, so resampled copies share their common past and a lineage
// costs one node per update, not one path per particle. A node keeps the scan
// of its update, so the best particle's map can be rebuilt from its path.
// Nodes are immutable once made; releasing a long chain is iterative (no deep
// recursion on destruction).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "core/common/laser_scan.h"
#include "core/common/pose.h"

namespace rbpf {

struct TrajectoryNode {
  TrajectoryNode(const Pose2& pose_in, int update_in, std::shared_ptr<const LaserScan> scan_in,
                 std::shared_ptr<const TrajectoryNode> parent_in)
      : pose(pose_in), update(update_in), scan(std::move(scan_in)), parent(std::move(parent_in)) {}
  ~TrajectoryNode();
  TrajectoryNode(const TrajectoryNode&) = delete;
  TrajectoryNode& operator=(const TrajectoryNode&) = delete;

  Pose2 pose;                              // corrected robot pose at this update
  int update = 0;                          // filter update number (0: first scan)
  std::shared_ptr<const LaserScan> scan;   // the scan integrated at this update
  std::shared_ptr<const TrajectoryNode> parent;
};

// The path from the root to `leaf`, root first.
std::vector<const TrajectoryNode*> lineage(const TrajectoryNode* leaf);

// The most recent node on the path of every leaf (the particles' most recent
// common ancestor; a leaf itself when it lies on every other leaf's path), or null when
// `leaves` is empty, holds a null, or the leaves share no node. Updates
// grow along a path, so the walk steps back the leaves with the latest update
// until they meet: O(total path length) at worst.
const TrajectoryNode* common_ancestor(const std::vector<const TrajectoryNode*>& leaves);

}  // namespace rbpf
