// Trajectory interpolation: a pose for every scan from the poses of the
// filter's updates.
//
// The filter corrects the robot's pose only at updates (every
// linear_update_m); the scans in between carry odometry only. A scan between
// updates u and u+1 is placed twice, forward from x_u and backward from
// x_{u+1}, each composed with the odometry in between, and the two are blended
// in proportion to time, so the path has no jumps at updates. Scans after the
// last update use the forward placement alone.
#pragma once

#include <vector>

#include "core/common/pose.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {

// What the filter keeps of every scan it accepted.
struct ScanRecord {
  double timestamp_s;
  Pose2 odometry;  // continuous odometry (jumps removed)
  int update;      // the last update at or before this scan
};

// One pose per record, in order. `path` is a lineage (root first, path[u]
// the node of update u) covering every record's update.
std::vector<TimedPose> interpolate_path(const std::vector<const TrajectoryNode*>& path,
                                        const std::vector<ScanRecord>& scans);

}  // namespace rbpf
