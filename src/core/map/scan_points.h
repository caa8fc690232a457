// ScanPoints: a LaserScan classified once per update and shared by all particles.
//
// Every reading is put in one of three classes:
//   hit       min_range < r < max_range and r <= usable_range: an endpoint that
//             is matched, weighted and recorded in the particle maps;
//   no-return r >= max_range or +inf, or a reading beyond usable_range:
//             nothing in the particle maps; in the output map (make_rays) a
//             reading beyond usable_range clears free space up to it, and one
//             at or beyond max_range (no return at all) only up to
//             min(usable_range, no_return_free_range_m), or not at all for 0;
//   invalid   NaN, -inf, r <= min_range: ignored.
// Hits keep their endpoint and their free-check point (the endpoint moved back
// towards the laser by sqrt(2) cells, GMapping's freeCellRatio) in the laser
// frame, so scoring a pose is one rotation per beam and no trigonometry.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "core/common/laser_scan.h"
#include "core/common/pose.h"
#include "core/map/map_options.h"

namespace rbpf {

class GridMap;

// How the laser's readings are classified (above), the only copy of the
// defaults. The benchmark logs' no-return values are 50-82 m, hence the max range.
struct SensorOptions {
  double max_range_m = 50.0;     // readings >= this are "no return"
  double usable_range_m = 80.0;  // readings beyond are not matched (maxUrange); clipped to max range
  double min_range_m = 0.0;      // readings <= this are invalid
  // A no-return clears free space in the output map up to this range only
  // (0: never; the particle maps never see it): cleared to the max range,
  // no-returns through doors and windows spray free cells outside the
  // building (docs/MAPS.md). A reading beyond usable_range_m but below the max
  // range is a real return and clears up to usable_range_m.
  double no_return_free_range_m = 5.0;
  int lskip = 0;  // match every (lskip+1)-th hit
};

struct BeamPoint {
  double x, y;    // endpoint in the laser frame [m]
  double fx, fy;  // free-check point in the laser frame [m]
};

struct Ray {
  double angle_rad;  // in the laser frame
  double range_m;    // the hit's range, else the free ray's (see above)
  bool hit;          // ends on an obstacle
};

struct ScanPoints {
  Pose2 laser_offset;
  std::vector<BeamPoint> hits;  // every hit beam
  std::vector<BeamPoint> matched;  // hits thinned by lskip: used by the matcher
  size_t no_return = 0;
  size_t invalid = 0;
};

ScanPoints make_scan_points(const LaserScan& scan, const SensorOptions& sensor, const MapOptions& map);

// A laser's pose, ready to carry its beams' points from the laser frame into
// the frame the pose is given in (the world, or another node's frame): the
// one place that transform is written.
struct LaserFrame {
  explicit LaserFrame(const Pose2& laser_pose)
      : x(laser_pose.x), y(laser_pose.y), c(std::cos(laser_pose.theta)), s(std::sin(laser_pose.theta)) {}
  double endpoint_x(const BeamPoint& b) const { return x + c * b.x - s * b.y; }
  double endpoint_y(const BeamPoint& b) const { return y + s * b.x + c * b.y; }
  double x, y, c, s;
};

// Records every hit of `points`, seen from `robot_pose`, in `map`.
void add_hits(const ScanPoints& points, const Pose2& robot_pose, GridMap* map);

// The rays used to build the output map (hits and clipped no-returns).
std::vector<Ray> make_rays(const LaserScan& scan, const SensorOptions& sensor);

}  // namespace rbpf
