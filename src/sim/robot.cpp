// Route geometry and the pure-pursuit unicycle controller.
#include "sim/robot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rbpf::sim_detail {
namespace {

constexpr double kMaxTurnRate = 0.6;   // rad/s
constexpr double kHeadingGain = 1.5;   // (rad/s) per rad of heading error
constexpr double kMaxAccel = 0.5;      // m/s^2
constexpr double kMaxAngAccel = 2.0;   // rad/s^2
constexpr double kLookahead = 0.6;     // m, distance of the pursued point
constexpr double kBrake = 0.4;         // m/s^2, planned deceleration before corners (< kMaxAccel)
constexpr double kMinCornerSpeed = 0.1;  // m/s
constexpr double kTurnRoom = 0.8;        // m of travel allowed for the turn at a corner

}  // namespace

RoutePath::RoutePath(const std::vector<Point2>& route) : pts_(route) {
  cum_.push_back(0.0);
  for (size_t i = 0; i < pts_.size(); ++i) {
    const Point2 a = pts_[i], b = pts_[(i + 1) % pts_.size()];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (!(len > 0.0)) throw std::invalid_argument("RoutePath: consecutive waypoints coincide");
    cum_.push_back(cum_.back() + len);
  }
  const size_t n = pts_.size();
  for (size_t i = 0; i < n; ++i) {
    const Point2 prev = pts_[(i + n - 1) % n], here = pts_[i], next = pts_[(i + 1) % n];
    const double in = std::atan2(here.y - prev.y, here.x - prev.x);
    const double out = std::atan2(next.y - here.y, next.x - here.x);
    turn_.push_back(std::abs(normalize_angle(out - in)));
  }
}

size_t RoutePath::segment_of(double r) const {
  const auto it = std::upper_bound(cum_.begin(), cum_.end(), r);
  const size_t i = static_cast<size_t>(it - cum_.begin());
  return std::clamp<size_t>(i, 1, pts_.size()) - 1;
}

Point2 RoutePath::at(double s) const {
  double r = std::fmod(s, lap_length());
  if (r < 0) r += lap_length();
  const size_t i = segment_of(r);
  const Point2 a = pts_[i], b = pts_[(i + 1) % pts_.size()];
  const double f = (r - cum_[i]) / (cum_[i + 1] - cum_[i]);
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
}

double RoutePath::closest(Point2 p, double s0, double window) const {
  const double lap = lap_length();
  double base = std::floor(s0 / lap) * lap;  // unwrapped arc length of pts_[0]
  size_t i = segment_of(s0 - base);
  double best_s = s0, best_d = std::numeric_limits<double>::infinity();
  for (;;) {
    const double lo = base + cum_[i], hi = base + cum_[i + 1];
    if (lo > s0 + window) break;
    // Project p onto segment i, then clamp into the window.
    const Point2 a = pts_[i], b = pts_[(i + 1) % pts_.size()];
    const double len = cum_[i + 1] - cum_[i];
    const double t = ((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) / (len * len);
    const double s = std::clamp(lo + t * len, std::max(lo, s0), std::min(hi, s0 + window));
    const Point2 q = at(s);
    const double d = std::hypot(p.x - q.x, p.y - q.y);
    if (d < best_d) best_d = d, best_s = s;
    if (++i == pts_.size()) i = 0, base += lap;
  }
  return best_s;
}

RouteFollower::RouteFollower(const std::vector<Point2>& route, double speed_mps)
    : path_(route), speed_(speed_mps) {
  pose_ = {route[0].x, route[0].y, std::atan2(route[1].y - route[0].y, route[1].x - route[0].x)};
}

double RouteFollower::corner_speed_limit() const {
  // A turn of phi at the rate limit takes v * phi / kMaxTurnRate metres; allow
  // kTurnRoom. Brake at kBrake to reach that speed at the corner.
  const double lap = path_.lap_length();
  double limit = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < path_.size(); ++i) {
    const double phi = path_.turn(i);
    if (phi < 1e-6) continue;
    const double v_corner = std::max(kMinCornerSpeed, kTurnRoom * kMaxTurnRate / phi);
    double ahead = std::fmod(path_.cum(i) - progress_, lap);  // distance to the corner
    if (ahead < 0) ahead += lap;
    limit = std::min(limit, std::sqrt(v_corner * v_corner + 2.0 * kBrake * ahead));
  }
  return limit;
}

void RouteFollower::step(double dt) {
  progress_ = path_.closest({pose_.x, pose_.y}, progress_, 2.0 * kLookahead);
  const Point2 goal = path_.at(progress_ + kLookahead);
  const double err = normalize_angle(std::atan2(goal.y - pose_.y, goal.x - pose_.x) - pose_.theta);
  const double w_cmd = std::clamp(kHeadingGain * err, -kMaxTurnRate, kMaxTurnRate);
  const double c = std::max(0.0, std::cos(err));
  // Slow down while turning (stop beyond 90 degrees), ahead of corners, and
  // so that the pure-pursuit arc (curvature 2 sin(err) / kLookahead) can be
  // driven within the turn-rate limit.
  const double arc_limit = kMaxTurnRate * kLookahead / (2.0 * std::max(1e-9, std::abs(std::sin(err))));
  const double v_cmd = std::min({speed_ * c * c, corner_speed_limit(), arc_limit});
  v_ += std::clamp(v_cmd - v_, -kMaxAccel * dt, kMaxAccel * dt);
  w_ += std::clamp(w_cmd - w_, -kMaxAngAccel * dt, kMaxAngAccel * dt);
  // Integrate with the midpoint heading.
  const double mid = pose_.theta + 0.5 * w_ * dt;
  pose_.x += v_ * dt * std::cos(mid);
  pose_.y += v_ * dt * std::sin(mid);
  pose_.theta = normalize_angle(pose_.theta + w_ * dt);
}

}  // namespace rbpf::sim_detail
