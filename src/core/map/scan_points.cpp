#include "core/map/scan_points.h"

#include <algorithm>
#include <cmath>

#include "core/map/grid_map.h"

namespace rbpf {
namespace {

enum class BeamClass { Hit, NoReturn, Invalid };

BeamClass classify(float r, double usable_m, const SensorOptions& c) {
  if (std::isnan(r) || r <= c.min_range_m) return BeamClass::Invalid;  // also -inf
  if (r >= c.max_range_m || r > usable_m) return BeamClass::NoReturn;  // also +inf
  return BeamClass::Hit;
}

double usable_range(const SensorOptions& c) { return std::min(c.usable_range_m, c.max_range_m); }

}  // namespace

ScanPoints make_scan_points(const LaserScan& scan, const SensorOptions& config, const MapOptions& map) {
  ScanPoints out;
  out.laser_offset = scan.laser_offset;
  out.hits.reserve(scan.ranges_m.size());
  const double usable_m = usable_range(config);
  const double free_back_m = map.delta_m * std::sqrt(2.0);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    switch (classify(r, usable_m, config)) {
      case BeamClass::Invalid: ++out.invalid; continue;
      case BeamClass::NoReturn: ++out.no_return; continue;
      case BeamClass::Hit: break;
    }
    const double a = scan.start_angle_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const double c = std::cos(a), s = std::sin(a);
    const double rf = std::max(0.0, r - free_back_m);
    out.hits.push_back({r * c, r * s, rf * c, rf * s});
  }
  const size_t stride = static_cast<size_t>(config.lskip) + 1;
  out.matched.reserve(out.hits.size() / stride + 1);
  for (size_t i = 0; i < out.hits.size(); i += stride) out.matched.push_back(out.hits[i]);
  return out;
}

std::vector<Ray> make_rays(const LaserScan& scan, const SensorOptions& config) {
  std::vector<Ray> rays;
  rays.reserve(scan.ranges_m.size());
  const double usable_m = usable_range(config);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    const BeamClass k = classify(r, usable_m, config);
    if (k == BeamClass::Invalid) continue;
    double range_m = usable_m;  // a return beyond the usable range
    if (k == BeamClass::Hit) {
      range_m = r;
    } else if (r >= config.max_range_m) {  // no return at all (+inf too)
      if (config.no_return_free_range_m <= 0.0) continue;
      range_m = std::min(usable_m, config.no_return_free_range_m);
    }
    const double a = scan.start_angle_rad + static_cast<double>(i) * scan.angle_increment_rad;
    rays.push_back({a, range_m, k == BeamClass::Hit});
  }
  return rays;
}

void add_hits(const ScanPoints& points, const Pose2& robot_pose, GridMap* map) {
  const LaserFrame laser(compose(robot_pose, points.laser_offset));
  for (const BeamPoint& b : points.hits) map->add_endpoint(laser.endpoint_x(b), laser.endpoint_y(b));
}

}  // namespace rbpf
