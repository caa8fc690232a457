// Simulated floor plans: walls as line segments, exact ray casting against
// them, and a closed route for the robot to drive.
//
// Units: metres and radians, world frame. A World is immutable once built.
#pragma once

#include <string>
#include <vector>

namespace rbpf {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

// A wall: the closed segment from a to b (zero thickness, opaque).
struct Segment {
  Point2 a;
  Point2 b;
};

class World {
 public:
  World(std::string name, std::vector<Segment> walls, std::vector<Point2> route);

  const std::string& name() const { return name_; }
  const std::vector<Segment>& walls() const { return walls_; }

  // Closed loop of waypoints: after the last one the robot heads back to the
  // first. The robot starts at route()[0], facing route()[1].
  const std::vector<Point2>& route() const { return route_; }

  // Distance t >= 0 along the ray origin + t * (cos angle, sin angle) to the
  // nearest wall with t <= max_range, or +infinity if there is none. A ray
  // running exactly along a wall (collinear) does not hit that wall.
  double cast_ray(Point2 origin, double angle, double max_range) const;

 private:
  std::string name_;
  std::vector<Segment> walls_;
  std::vector<Point2> route_;
};

// Names accepted by make_world(); the first is the default ("office").
std::vector<std::string> world_names();

// Builds a named world. Throws std::invalid_argument naming the known worlds
// if `name` is not one of them.
World make_world(const std::string& name);

}  // namespace rbpf
