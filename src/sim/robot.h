// The simulated robot: a unicycle that drives a world's closed route by pure
// pursuit. Metres, radians, seconds; world frame.
#pragma once

#include <cstddef>
#include <vector>

#include "core/common/pose.h"
#include "sim/world.h"

namespace rbpf::sim_detail {

// A closed route as a polyline parametrised by arc length s (m). Arc lengths
// are "unwrapped": s and s + lap_length() are the same place.
class RoutePath {
 public:
  explicit RoutePath(const std::vector<Point2>& route);  // >= 2 distinct points

  double lap_length() const { return cum_.back(); }
  Point2 at(double s) const;
  // Arc length of the route point closest to p among s in [s0, s0 + window].
  double closest(Point2 p, double s0, double window) const;
  // Turn (rad, in [0, pi]) of the route at waypoint i; its arc length is cum(i).
  double turn(size_t i) const { return turn_[i]; }
  double cum(size_t i) const { return cum_[i]; }
  size_t size() const { return pts_.size(); }

 private:
  size_t segment_of(double r) const;  // r in [0, lap_length())
  std::vector<Point2> pts_;
  std::vector<double> cum_;  // cum_[i]: arc length at pts_[i]; back(): lap length
  std::vector<double> turn_;
};

// Starts at route[0] facing route[1], at rest. Each step it updates its
// progress s along the route (forward only) and steers at the route point a
// look-ahead distance further on, which rounds corners and pulls it back onto
// the line. Turn rate <= 0.6 rad/s; speed <= `speed`, lower while the heading
// error is large, and braked ahead of each corner to a speed at which the
// turn fits in about two look-ahead distances; both are acceleration-limited.
class RouteFollower {
 public:
  RouteFollower(const std::vector<Point2>& route, double speed_mps);

  const Pose2& pose() const { return pose_; }
  void step(double dt_s);

 private:
  double corner_speed_limit() const;  // m/s, at the current progress

  RoutePath path_;
  double speed_;
  double progress_ = 0.0;  // m along the route (unwrapped)
  Pose2 pose_;
  double v_ = 0.0, w_ = 0.0;  // m/s, rad/s
};

}  // namespace rbpf::sim_detail
