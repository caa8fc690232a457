// Floor plans of the simulator and exact ray casting against their walls.
#include "sim/world.h"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <utility>

namespace rbpf {

World::World(std::string name, std::vector<Segment> walls, std::vector<Point2> route)
    : name_(std::move(name)), walls_(std::move(walls)), route_(std::move(route)) {
  if (route_.size() < 2) throw std::invalid_argument("World: a route needs at least 2 waypoints");
}

double World::cast_ray(Point2 origin, double angle, double max_range) const {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : walls_) {
    // Solve origin + t*d = a + u*e with e = b - a, by 2D cross products.
    const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y;
    const double denom = dx * ey - dy * ex;  // cross(d, e)
    if (std::abs(denom) < 1e-12) continue;   // parallel or collinear: no hit
    const double wx = s.a.x - origin.x, wy = s.a.y - origin.y;
    const double t = (wx * ey - wy * ex) / denom;  // cross(w, e) / cross(d, e)
    const double u = (wx * dy - wy * dx) / denom;  // cross(w, d) / cross(d, e)
    if (t >= 0.0 && u >= 0.0 && u <= 1.0 && t <= max_range && t < best) best = t;
  }
  return best;
}

namespace {

// Collects wall segments; walls are axis-aligned with optional door gaps.
class PlanBuilder {
 public:
  explicit PlanBuilder(double door_width) : door_(door_width) {}

  void segment(double x0, double y0, double x1, double y1) {
    walls_.push_back({{x0, y0}, {x1, y1}});
  }

  // Horizontal wall at height y from x0 to x1 (x0 < x1), with a gap of the
  // door width centred on each x in `doors` (ascending).
  void hwall(double y, double x0, double x1, std::initializer_list<double> doors = {}) {
    double from = x0;
    for (double c : doors) {
      segment(from, y, c - door_ / 2, y);
      from = c + door_ / 2;
    }
    segment(from, y, x1, y);
  }

  // Vertical wall at x from y0 to y1 (y0 < y1), doors centred on each y.
  void vwall(double x, double y0, double y1, std::initializer_list<double> doors = {}) {
    double from = y0;
    for (double c : doors) {
      segment(x, from, x, c - door_ / 2);
      from = c + door_ / 2;
    }
    segment(x, from, x, y1);
  }

  // Axis-aligned box [x0, x1] x [y0, y1]: furniture, pillars.
  void box(double x0, double y0, double x1, double y1) {
    segment(x0, y0, x1, y0);
    segment(x1, y0, x1, y1);
    segment(x1, y1, x0, y1);
    segment(x0, y1, x0, y0);
  }

  // Square pillar of side 0.4 m centred on (x, y), e.g. where walls meet.
  void column(double x, double y) { box(x - 0.2, y - 0.2, x + 0.2, y + 0.2); }

  // Open polyline through the points (>= 2), e.g. slanted or stepped walls.
  void polyline(std::initializer_list<Point2> points) {
    const Point2* prev = nullptr;
    for (const Point2& q : points) {
      if (prev) segment(prev->x, prev->y, q.x, q.y);
      prev = &q;
    }
  }

  // An interruption of a wall centred at `at`, `width` wide: a doorway
  // recess `depth` deep (signed: towards +y for an hwall_notched, +x for a
  // vwall_notched), or a plain opening (a door into a room) if depth is 0.
  struct Notch {
    double at, width, depth;
  };

  // Horizontal wall at y from x0 to x1 with notches at ascending x.
  void hwall_notched(double y, double x0, double x1, std::initializer_list<Notch> notches) {
    double from = x0;
    for (const Notch& n : notches) {
      const double l = n.at - n.width / 2, r = n.at + n.width / 2;
      segment(from, y, l, y);
      if (n.depth != 0.0) polyline({{l, y}, {l, y + n.depth}, {r, y + n.depth}, {r, y}});
      from = r;
    }
    segment(from, y, x1, y);
  }

  // Vertical wall at x from y0 to y1 with notches at ascending y.
  void vwall_notched(double x, double y0, double y1, std::initializer_list<Notch> notches) {
    double from = y0;
    for (const Notch& n : notches) {
      const double l = n.at - n.width / 2, r = n.at + n.width / 2;
      segment(x, from, x, l);
      if (n.depth != 0.0) polyline({{x, l}, {x + n.depth, l}, {x + n.depth, r}, {x, r}});
      from = r;
    }
    segment(x, from, x, y1);
  }

  std::vector<Segment> take() { return std::move(walls_); }

 private:
  double door_;
  std::vector<Segment> walls_;
};

// "office": a 30 m x 20 m floor. A 2.5 m wide corridor loop (centre line a
// 17.5 m x 7.5 m rectangle, x 6.25..23.75, y 6.25..13.75) runs between a
// ring of outer rooms (5 m deep) and a central 15 m x 5 m block of four
// rooms. Every room has a 1.2 m door; pillars stand where walls meet, a few
// cabinets line the corridor, and furniture fills the rooms, so there is
// structure every few metres. Door spacing differs per side to avoid
// symmetric (aliased) places. The route drives the loop counter-clockwise
// and makes a small tour of the south room at x 11..17 on every lap.
World make_office() {
  PlanBuilder p(1.2);
  // Building shell.
  p.hwall(0, 0, 30);
  p.hwall(20, 0, 30);
  p.vwall(0, 0, 20);
  p.vwall(30, 0, 20);
  // Corridor, outer side (doors into the outer rooms).
  p.hwall(5, 5, 25, {8, 14, 19, 23});
  p.hwall(15, 5, 25, {7.5, 12, 17, 22.5});
  p.vwall(5, 5, 15, {8, 13});
  p.vwall(25, 5, 15, {7, 12.5});
  // Partitions between outer rooms; corner rooms open into their neighbours.
  for (double x : {5.0, 11.0, 17.0, 21.0, 25.0}) p.vwall(x, 0, 5);
  for (double x : {5.0, 10.0, 14.0, 20.0, 25.0}) p.vwall(x, 15, 20);
  p.hwall(5, 0, 5, {2.5});
  p.hwall(11, 0, 5);
  p.hwall(15, 0, 5, {2.5});
  p.hwall(5, 25, 30, {27.5});
  p.hwall(9, 25, 30);
  p.hwall(15, 25, 30, {27.5});
  // Central block [7.5, 22.5] x [7.5, 12.5]: rooms A | B | C (south) / D (north).
  p.hwall(7.5, 7.5, 22.5, {10, 20});
  p.hwall(12.5, 7.5, 22.5, {9, 15, 19.5});
  p.vwall(7.5, 7.5, 12.5, {10});
  p.vwall(22.5, 7.5, 12.5, {11.25});
  p.vwall(12.5, 7.5, 12.5);
  p.vwall(17, 7.5, 12.5);
  p.hwall(10, 17, 22.5);
  // Pillars at wall junctions and corners along the corridor.
  for (auto [x, y] : std::initializer_list<std::pair<double, double>>{
           {11, 5}, {17, 5}, {21, 5}, {10, 15}, {14, 15}, {20, 15}, {5, 11}, {25, 9},
           {5, 5}, {25, 5}, {5, 15}, {25, 15}, {7.5, 7.5}, {22.5, 7.5}, {7.5, 12.5},
           {22.5, 12.5}, {12.5, 7.5}, {17, 7.5}, {12.5, 12.5}, {17, 12.5}, {22.5, 10}})
    p.column(x, y);
  // Corridor furniture (>= 0.75 m clear of the route's centre line).
  p.box(14.4, 14.6, 16.0, 15.0);  // bench, north corridor
  p.box(24.6, 9.8, 25.0, 11.2);   // cabinet, east corridor
  p.box(15.5, 7.0, 16.1, 7.5);    // plant, south corridor
  p.box(5.0, 9.5, 5.5, 10.0);     // water cooler, west corridor
  // Room furniture, south rooms (west to east).
  p.box(0.5, 0.5, 2.0, 1.3);
  p.box(3.5, 3.0, 4.5, 4.5);
  p.box(6.0, 1.0, 8.0, 1.8);
  p.box(8.8, 0.4, 10.6, 1.2);
  p.box(5.2, 2.5, 5.6, 4.5);
  p.box(11.2, 0.4, 12.0, 2.2);    // toured room: kept clear of the route
  p.box(15.9, 0.2, 16.8, 0.9);
  p.box(13.6, 0.2, 14.6, 0.7);
  p.box(15.8, 3.4, 16.4, 4.0);
  p.box(18.0, 2.0, 20.0, 3.0);
  p.box(21.3, 0.3, 22.0, 3.0);
  p.box(23.5, 3.5, 24.7, 4.7);
  p.box(26.0, 0.3, 29.0, 0.9);
  // East, north and west rooms.
  p.box(28.0, 5.3, 29.7, 6.5);
  p.box(27.0, 10.0, 28.0, 14.0);
  p.box(29.3, 9.5, 29.8, 11.0);
  p.box(26.0, 18.5, 27.0, 19.7);
  p.box(28.5, 16.0, 29.7, 17.0);
  p.box(6.0, 18.0, 7.5, 19.5);
  p.box(8.5, 16.2, 9.7, 17.0);
  p.box(10.3, 16.5, 11.0, 19.5);
  p.box(15.0, 17.5, 17.0, 18.5);
  p.box(18.5, 19.2, 19.7, 19.8);
  p.box(21.0, 16.0, 23.0, 16.8);
  p.box(23.8, 18.0, 24.7, 19.7);
  p.box(1.0, 17.0, 2.0, 19.0);
  p.box(0.3, 6.0, 1.0, 9.0);
  p.box(3.0, 9.5, 4.0, 10.5);
  p.box(1.5, 13.5, 3.0, 14.5);
  // Central rooms.
  p.box(9.0, 9.5, 11.0, 10.5);
  p.box(13.0, 8.0, 13.6, 12.0);
  p.box(15.5, 8.0, 16.5, 9.0);
  p.box(19.0, 8.3, 21.5, 9.2);
  p.box(17.5, 10.5, 18.5, 11.5);
  p.box(21.0, 11.8, 22.0, 12.2);

  std::vector<Point2> route = {
      {8.0, 6.25},                               // start, heading east
      {14.0, 6.25}, {14.0, 4.0},                 // into the south room ...
      {15.0, 2.8},  {13.0, 2.8}, {14.0, 4.0},    // ... around a triangle ...
      {14.0, 6.25},                              // ... and back out
      {23.75, 6.25}, {23.75, 13.75}, {6.25, 13.75}, {6.25, 6.25}};
  return World("office", p.take(), std::move(route));
}

// "corridor-loop": an 18 m x 10 m rectangular corridor (2 m wide) around a
// solid 14 m x 6 m block, with alcoves in the outer wall and pillars on the
// block, at irregular spacing. No rooms; the route is the plain loop.
World make_corridor_loop() {
  PlanBuilder p(1.5);  // "doors" here are the mouths of 0.5 m deep alcoves
  p.hwall(0, 0, 18, {4.5, 11.0});
  p.hwall(10, 0, 18, {7.0, 14.5});
  p.vwall(0, 0, 10, {6.0});
  p.vwall(18, 0, 10, {3.5});
  auto alcove_h = [&p](double cx, double y, double depth) {
    p.segment(cx - 0.75, y, cx - 0.75, y + depth);
    p.segment(cx - 0.75, y + depth, cx + 0.75, y + depth);
    p.segment(cx + 0.75, y + depth, cx + 0.75, y);
  };
  auto alcove_v = [&p](double x, double cy, double depth) {
    p.segment(x, cy - 0.75, x + depth, cy - 0.75);
    p.segment(x + depth, cy - 0.75, x + depth, cy + 0.75);
    p.segment(x + depth, cy + 0.75, x, cy + 0.75);
  };
  alcove_h(4.5, 0, -0.5);
  alcove_h(11.0, 0, -0.5);
  alcove_h(7.0, 10, 0.5);
  alcove_h(14.5, 10, 0.5);
  alcove_v(0, 6.0, -0.5);
  alcove_v(18, 3.5, 0.5);
  p.box(2, 2, 16, 8);  // the central block
  for (auto [x, y] : std::initializer_list<std::pair<double, double>>{
           {5.0, 2.0}, {9.5, 2.0}, {13.0, 2.0}, {4.0, 8.0}, {10.5, 8.0}, {16.0, 5.5}, {2.0, 4.0}})
    p.column(x, y);
  p.box(8.5, 9.6, 10.0, 10.0);  // bench on the north wall
  std::vector<Point2> route = {{4.0, 1.0}, {17.0, 1.0}, {17.0, 9.0}, {1.0, 9.0}, {1.0, 1.0}};
  return World("corridor-loop", p.take(), std::move(route));
}

// "big-loop": a ring of 2-3 m wide corridors around a solid 70 m x 40 m
// block ([10, 80] x [10, 50]); the route is the ring's centre line, 1.1 m
// off the block (a 72.2 m x 42.2 m rectangle, 228.8 m a lap), driven
// counter-clockwise from a start hall on the south side, long enough for
// the filter to drift metres before it comes back. Along the corridors the
// outer wall steps in and out (widths 2.0-3.0 m), and doorway recesses in
// both walls, pillars on the block and doors into side rooms on the outer
// side follow at irregular, non-periodic spacing, so a scan matcher can place
// itself along the corridor. One exception: the middle 39 m of the north
// corridor (x 24..63) is bare on both sides, where nothing but odometry tells
// how far the robot went; with perfect walls everywhere else the filter
// hardly drifts, and since a uniform odometry scale error cancels around a
// closed loop, it is this stretch that leaves the loop open (see the model
// in simulator.cpp). The start hall (x 12..27, y -0.4..10) has slanted
// walls, a bay, a deep niche in the block and some furniture: nothing else
// looks like it. No ray from the route escapes the building;
// rays along the corridors run beyond a 30 m laser's range.
World make_big_loop() {
  using N = PlanBuilder::Notch;
  PlanBuilder p(1.0);  // 1 m doors
  // South corridor, outer (south) side, west to east: outer wall y = 10 - width.
  p.hwall(7.8, 7.8, 12.0);
  p.polyline({{12.0, 7.8}, {12.0, 3.2}, {14.2, 1.0}, {20.5, 1.0}, {20.5, -0.4},   // start hall
              {23.0, -0.4}, {23.0, 1.0}, {27.0, 1.0}, {27.0, 4.6}, {25.4, 7.6}});
  p.hwall_notched(7.6, 25.4, 33.0, {N{29.8, 0.9, -0.4}});
  p.segment(33.0, 7.6, 33.0, 8.0);
  p.hwall_notched(8.0, 33.0, 41.5, {N{37.0, 1.0, 0.0}});  // door of a side room
  p.segment(41.5, 8.0, 41.5, 7.4);
  p.hwall(7.4, 41.5, 47.0);
  p.segment(47.0, 7.4, 47.0, 7.8);
  p.hwall_notched(7.8, 47.0, 60.0, {N{50.3, 1.2, -0.5}, N{57.6, 0.9, -0.4}});
  p.segment(60.0, 7.8, 60.0, 7.0);
  p.hwall(7.0, 60.0, 64.5);
  p.segment(64.5, 7.0, 64.5, 7.8);
  p.hwall_notched(7.8, 64.5, 82.2, {N{70.0, 1.0, 0.0}, N{77.2, 1.4, -0.5}});
  // East corridor, outer (east) side, south to north: x = 80 + width.
  p.vwall_notched(82.2, 7.8, 16.0, {N{12.4, 1.0, 0.4}});
  p.segment(82.2, 16.0, 82.5, 16.0);
  p.vwall_notched(82.5, 16.0, 22.5, {N{19.2, 1.0, 0.0}});
  p.segment(82.5, 22.5, 82.0, 22.5);
  p.vwall(82.0, 22.5, 31.0);
  p.segment(82.0, 31.0, 83.0, 31.0);
  p.vwall_notched(83.0, 31.0, 38.0, {N{35.6, 1.6, 0.6}});
  p.segment(83.0, 38.0, 82.2, 38.0);
  p.vwall_notched(82.2, 38.0, 52.2, {N{42.0, 1.4, 0.5}, N{47.5, 1.0, 0.0}});
  // North corridor, outer (north) side, west to east: y = 50 + width. Its
  // middle (x 24..63) is bare on both sides: see the comment above.
  p.hwall_notched(52.2, 7.8, 24.0, {N{14.0, 1.0, 0.0}, N{20.5, 1.5, 0.6}});
  p.segment(24.0, 52.2, 24.0, 52.0);
  p.hwall(52.0, 24.0, 63.0);
  p.segment(63.0, 52.0, 63.0, 52.6);
  p.hwall_notched(52.6, 63.0, 71.0, {N{67.0, 1.0, 0.0}});
  p.segment(71.0, 52.6, 71.0, 52.2);
  p.hwall_notched(52.2, 71.0, 82.2, {N{76.0, 1.2, 0.4}});
  // West corridor, outer (west) side, south to north: x = 10 - width.
  p.vwall(7.8, 7.8, 15.5);
  p.segment(7.8, 15.5, 7.0, 15.5);
  p.vwall(7.0, 15.5, 21.0);
  p.segment(7.0, 21.0, 7.8, 21.0);
  p.vwall_notched(7.8, 21.0, 27.0, {N{24.0, 1.2, -0.5}});
  p.segment(7.8, 27.0, 8.0, 27.0);
  p.vwall(8.0, 27.0, 37.0);
  p.segment(8.0, 37.0, 7.5, 37.0);
  p.vwall_notched(7.5, 37.0, 44.0, {N{40.0, 1.0, 0.0}});
  p.segment(7.5, 44.0, 7.8, 44.0);
  p.vwall(7.8, 44.0, 52.2);
  // The block, with doorway recesses (the south wall's first two are the
  // start hall's niches) and pillars on its walls.
  p.hwall_notched(10.0, 10.0, 80.0, {N{17.8, 3.0, 1.6}, N{23.6, 1.2, 0.5}, N{35.2, 1.2, 0.4},
                                     N{44.8, 1.5, 0.8}, N{58.5, 1.0, 0.4}, N{73.3, 2.0, 1.2}});
  p.vwall_notched(80.0, 10.0, 50.0, {N{13.7, 1.0, -0.5}, N{27.2, 1.6, -1.0}, N{40.6, 1.2, -0.4}});
  p.hwall_notched(50.0, 10.0, 80.0, {N{76.5, 1.2, -0.4}});
  p.vwall_notched(10.0, 10.0, 50.0, {N{18.7, 1.0, 0.4}, N{31.5, 1.6, 0.9}, N{46.2, 1.2, 0.5}});
  for (auto [x, y] : std::initializer_list<std::pair<double, double>>{
           {52.0, 10.0}, {66.5, 10.0}, {78.2, 10.0}, {80.0, 20.5}, {80.0, 35.5}, {80.0, 46.0},
           {68.0, 50.0}, {17.0, 50.0}, {10.0, 41.0}, {10.0, 25.0},
           {10.0, 13.0}})
    p.column(x, y);
  // Start hall furniture: a reception desk, a pillar, a planter, a slanted bench.
  p.box(15.4, 4.2, 18.0, 4.9);
  p.column(21.6, 5.4);
  p.box(13.0, 5.6, 13.6, 6.2);
  p.segment(23.4, 2.4, 25.6, 3.4);
  p.box(24.0, 5.8, 24.8, 6.6);
  // Corridor furniture (>= 0.75 m clear of the route): a bench in the south
  // corridor's wide stretch, a free-standing pillar in the east one's.
  p.box(61.0, 7.0, 62.6, 7.4);
  p.column(82.6, 33.2);
  // Side rooms behind the doors, each with some furniture.
  p.vwall(34.5, 3.5, 8.0);  // south, door at x 37
  p.vwall(40.0, 3.5, 8.0);
  p.hwall(3.5, 34.5, 40.0);
  p.box(35.2, 4.0, 37.6, 4.8);
  p.box(38.8, 6.0, 39.6, 7.6);
  p.vwall(66.0, 2.5, 7.8);  // south, door at x 70
  p.vwall(74.5, 2.5, 7.8);
  p.hwall(2.5, 66.0, 74.5);
  p.box(67.0, 3.2, 69.0, 4.2);
  p.box(72.0, 5.5, 73.8, 6.3);
  p.column(71.0, 3.5);
  p.hwall(16.0, 82.5, 88.0);  // east, door at y 19.2
  p.hwall(22.5, 82.5, 88.0);
  p.vwall(88.0, 16.0, 22.5);
  p.box(85.0, 17.0, 87.4, 18.0);
  p.box(86.8, 20.5, 87.6, 22.0);
  p.hwall(44.5, 82.2, 87.0);  // east, door at y 47.5
  p.hwall(51.5, 82.2, 87.0);
  p.vwall(87.0, 44.5, 51.5);
  p.box(84.5, 48.5, 86.5, 49.3);
  p.vwall(63.0, 52.6, 58.0);  // north, door at x 67
  p.vwall(71.0, 52.6, 58.0);
  p.hwall(58.0, 63.0, 71.0);
  p.box(64.0, 56.0, 66.5, 57.2);
  p.box(69.2, 53.4, 70.4, 54.2);
  p.vwall(10.5, 52.2, 56.5);  // north, door at x 14
  p.vwall(17.5, 52.2, 56.5);
  p.hwall(56.5, 10.5, 17.5);
  p.box(11.2, 55.0, 13.0, 56.0);
  p.box(15.8, 53.2, 16.8, 54.6);
  p.hwall(37.0, 2.0, 7.5);  // west, door at y 40
  p.hwall(44.0, 2.0, 7.5);
  p.vwall(2.0, 37.0, 44.0);
  p.box(2.6, 38.0, 3.6, 40.5);
  p.box(5.0, 42.6, 6.8, 43.4);

  std::vector<Point2> route = {{15.0, 8.9},  // start in the hall, heading east
                               {81.1, 8.9}, {81.1, 51.1}, {8.9, 51.1}, {8.9, 8.9}};
  return World("big-loop", p.take(), std::move(route));
}

// "corridor-rooms": a 72 m straight corridor (2.4 m wide, y 10..12.4, its
// centre line y = 11.2) with ten 5 m x 4.5 m rooms hung off it, five on each
// side at irregular spacing, each behind a 1.2 m door. The rooms are alike
// (the same size, furniture of the same kinds in slightly different places):
// a filter whose corridor drifts can fit a room in twice, turned. Pillars
// stand on the corridor walls every few metres at irregular spacing. The
// route starts at the west end heading east, goes into every room in turn
// (through the door, around a triangle, back out), turns round at the east
// end and drives the corridor back to the start without entering a room.
// Closed: no ray from the route leaves the building.
World make_corridor_rooms() {
  constexpr double kSouth = 10.0, kNorth = 12.4, kMid = 11.2, kLength = 72.0;
  constexpr double kDepth = 4.5, kHalfWidth = 2.5;
  struct Room {
    double cx;
    bool north;
  };
  const Room rooms[] = {{7.0, true},   {12.5, false}, {19.5, true},  {26.0, false}, {33.0, true},
                        {40.5, false}, {46.5, true},  {53.0, false}, {60.5, true},  {66.0, false}};
  PlanBuilder p(1.2);
  p.hwall(kSouth, 0, kLength, {12.5, 26.0, 40.5, 53.0, 66.0});
  p.hwall(kNorth, 0, kLength, {7.0, 19.5, 33.0, 46.5, 60.5});
  p.vwall(0, kSouth, kNorth);
  p.vwall(kLength, kSouth, kNorth);
  for (double x : {2.7, 10.1, 16.4, 23.2, 29.9, 36.1, 43.8, 49.6, 57.3, 63.2, 69.4}) p.column(x, kNorth);
  for (double x : {4.3, 9.2, 15.8, 21.7, 30.6, 37.4, 44.1, 50.2, 56.5, 62.7, 70.1}) p.column(x, kSouth);
  std::vector<Point2> route = {{2.0, kMid}};
  int index = 0;
  for (const Room& r : rooms) {
    // Room walls; s = +1 for a room to the north (away from the corridor: +y).
    const double s = r.north ? 1.0 : -1.0, wall = r.north ? kNorth : kSouth, back = wall + s * kDepth;
    const double x0 = r.cx - kHalfWidth, x1 = r.cx + kHalfWidth;
    p.segment(x0, wall, x0, back);
    p.segment(x1, wall, x1, back);
    p.segment(x0, back, x1, back);
    // Furniture, >= 0.75 m clear of the triangle (x cx +- 1, 1.2..2.4 m into
    // the room): a desk on the back wall, a cabinet on a side wall, a box in
    // a front corner; where along its wall each stands varies per room.
    const double shift = 0.3 * ((index * 7) % 5 - 2);  // -0.6 .. 0.6 m
    const auto box = [&](double xa, double da, double xb, double db) {  // d: depth into the room
      p.box(std::min(xa, xb), std::min(wall + s * da, wall + s * db), std::max(xa, xb),
            std::max(wall + s * da, wall + s * db));
    };
    box(r.cx - 0.8 + shift, kDepth - 0.6, r.cx + 0.6 + shift, kDepth - 0.1);
    const double side = index % 2 == 0 ? x1 - 0.5 : x0 + 0.5;
    box(side, 1.6 + 0.2 * (index % 3), index % 2 == 0 ? x1 - 0.1 : x0 + 0.1, 2.8 + 0.2 * (index % 3));
    const double corner = index % 3 == 0 ? x0 + 0.2 : x1 - 0.2;
    box(corner, 0.2, corner + (index % 3 == 0 ? 0.6 : -0.6), 0.7);
    // The tour: in through the door, around the triangle, back out.
    const double in = wall + s * 1.2, deep = wall + s * 2.4;
    route.push_back({r.cx, kMid});
    route.push_back({r.cx, in});
    route.push_back({r.cx + s, deep});
    route.push_back({r.cx - s, deep});
    route.push_back({r.cx, in});
    route.push_back({r.cx, kMid});
    ++index;
  }
  route.push_back({kLength - 2.0, kMid});  // the turn at the east end; then back to the start
  return World("corridor-rooms", p.take(), std::move(route));
}

}  // namespace

std::vector<std::string> world_names() { return {"office", "corridor-loop", "big-loop", "corridor-rooms"}; }

World make_world(const std::string& name) {
  if (name == "office") return make_office();
  if (name == "corridor-loop") return make_corridor_loop();
  if (name == "big-loop") return make_big_loop();
  if (name == "corridor-rooms") return make_corridor_rooms();
  std::string known;
  for (const std::string& n : world_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("world: unknown world '" + name + "' (known: " + known + ")");
}

}  // namespace rbpf
