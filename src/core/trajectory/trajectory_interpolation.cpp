#include "core/trajectory/trajectory_interpolation.h"

#include <algorithm>

namespace rbpf {

std::vector<TimedPose> interpolate_path(const std::vector<const TrajectoryNode*>& path,
                                        const std::vector<ScanRecord>& scans) {
  std::vector<TimedPose> out;
  out.reserve(scans.size());
  auto place = [&](size_t u, const Pose2& odometry) {
    return compose(path[u]->pose, between(path[u]->scan->odometry, odometry));
  };
  for (const ScanRecord& r : scans) {
    const size_t u = static_cast<size_t>(r.update);
    Pose2 x = place(u, r.odometry);
    if (u + 1 < path.size()) {
      const double t0 = path[u]->scan->timestamp_s, t1 = path[u + 1]->scan->timestamp_s;
      const double f = t1 > t0 ? std::clamp((r.timestamp_s - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
      const Pose2 b = place(u + 1, r.odometry);
      x = {x.x + f * (b.x - x.x), x.y + f * (b.y - x.y),
           normalize_angle(x.theta + f * normalize_angle(b.theta - x.theta))};
    }
    out.push_back({r.timestamp_s, x});
  }
  return out;
}

}  // namespace rbpf
