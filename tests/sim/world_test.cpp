// Ray casting against hand-placed walls, and sanity of the built-in worlds.
#include "sim/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/pose.h"

namespace rbpf {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

World one_wall_at_x5() {
  return World("test", {{{5, -100}, {5, 100}}}, {{0, 0}, {1, 0}});
}

TEST(WorldTest, RayHitsWallAtKnownDistance) {
  const World w = one_wall_at_x5();
  EXPECT_NEAR(w.cast_ray({0, 0}, 0.0, 30.0), 5.0, 1e-12);
  EXPECT_NEAR(w.cast_ray({0, 0}, kPi / 3, 30.0), 10.0, 1e-12);   // 5 / cos 60 deg
  EXPECT_NEAR(w.cast_ray({0, 0}, -kPi / 3, 30.0), 10.0, 1e-12);
  EXPECT_NEAR(w.cast_ray({2, 7}, 0.0, 30.0), 3.0, 1e-12);
}

TEST(WorldTest, RayAwayFromWallOrOutOfRangeIsInfinite) {
  const World w = one_wall_at_x5();
  EXPECT_EQ(w.cast_ray({0, 0}, kPi, 30.0), kInf);
  EXPECT_EQ(w.cast_ray({0, 0}, kPi / 2, 30.0), kInf);        // parallel to the wall
  EXPECT_EQ(w.cast_ray({0, 0}, kPi / 3, 9.99), kInf);        // hit at 10 m is beyond range
  EXPECT_NEAR(w.cast_ray({0, 0}, kPi / 3, 10.0), 10.0, 1e-12);  // range is inclusive
}

TEST(WorldTest, NearestOfSeveralWallsAndSegmentEnds) {
  const World w("test", {{{5, -1}, {5, 1}}, {{3, -1}, {3, 1}}, {{-4, -1}, {-4, 1}}},
                {{0, 0}, {1, 0}});
  EXPECT_NEAR(w.cast_ray({0, 0}, 0.0, 30.0), 3.0, 1e-12);
  EXPECT_NEAR(w.cast_ray({0, 0}, kPi, 30.0), 4.0, 1e-12);
  // tan(atan(0.5)) * 3 = 1.5 > 1: misses the short wall at x=3; at x=5 the
  // ray is at y = 2.5, past that wall's end too.
  EXPECT_EQ(w.cast_ray({0, 0}, std::atan(0.5), 30.0), kInf);
  // Exactly through the end point (3, 1) still counts as a hit.
  EXPECT_NEAR(w.cast_ray({0, 0}, std::atan2(1.0, 3.0), 30.0), std::hypot(3.0, 1.0), 1e-12);
}

TEST(WorldTest, RayFromInsideBoxHitsEverySide) {
  const World w("box", {{{0, 0}, {4, 0}}, {{4, 0}, {4, 2}}, {{4, 2}, {0, 2}}, {{0, 2}, {0, 0}}},
                {{1, 1}, {2, 1}});
  EXPECT_NEAR(w.cast_ray({1, 1}, 0.0, 30.0), 3.0, 1e-12);
  EXPECT_NEAR(w.cast_ray({1, 1}, kPi / 2, 30.0), 1.0, 1e-12);
  EXPECT_NEAR(w.cast_ray({1, 1}, kPi, 30.0), 1.0, 1e-12);
  EXPECT_NEAR(w.cast_ray({1, 1}, -kPi / 4, 30.0), std::sqrt(2.0), 1e-12);
}

TEST(WorldTest, NamesAndUnknownWorld) {
  const std::vector<std::string> names = world_names();
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(names.front(), "office");
  EXPECT_NE(std::find(names.begin(), names.end(), "big-loop"), names.end());
  for (const std::string& n : names) EXPECT_EQ(make_world(n).name(), n);
  try {
    make_world("mars");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("mars"), std::string::npos) << msg;
    for (const std::string& n : names) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
}

TEST(WorldTest, OfficeIsThirtyByTwentyMetres) {
  const World w = make_world("office");
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  for (const Segment& s : w.walls())
    for (const Point2& p : {s.a, s.b}) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  EXPECT_EQ(x0, 0.0);
  EXPECT_EQ(y0, 0.0);
  EXPECT_EQ(x1, 30.0);
  EXPECT_EQ(y1, 20.0);
}

// Points every 0.25 m along the closed route.
std::vector<Point2> route_samples(const World& w) {
  std::vector<Point2> out;
  const auto& r = w.route();
  for (size_t i = 0; i < r.size(); ++i) {
    const Point2 a = r[i], b = r[(i + 1) % r.size()];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / 0.25)));
    for (int k = 0; k < n; ++k)
      out.push_back({a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n});
  }
  return out;
}

// The diagonal of the bounding box of a world's walls: no ray from inside a
// closed world goes further than that.
double wall_extent(const World& w) {
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  for (const Segment& s : w.walls())
    for (const Point2& p : {s.a, s.b}) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  return std::hypot(x1 - x0, y1 - y0);
}

// Closed: every ray from anywhere on the route hits a wall, within 30 m in
// the small worlds (the laser sees a wall in every direction), within the
// world's extent in big-loop and corridor-rooms (their corridors are longer
// than the laser's range).
// Clear: the route keeps at least 0.5 m from every wall (ray-sampled).
TEST(WorldTest, WorldsAreClosedAndRoutesAreClear) {
  for (const std::string& name : world_names()) {
    const World w = make_world(name);
    const double range = name == "big-loop" || name == "corridor-rooms" ? wall_extent(w) : 30.0;
    for (const Point2& p : route_samples(w)) {
      double nearest = kInf, within_30 = 0;
      for (int i = 0; i < 720; ++i) {
        const double d = w.cast_ray(p, i * kPi / 360, range);
        ASSERT_TRUE(std::isfinite(d)) << name << ": ray " << i << " from (" << p.x << ", "
                                      << p.y << ") escapes";
        nearest = std::min(nearest, d);
        if (d <= 30.0) ++within_30;
      }
      EXPECT_GE(nearest, 0.5) << name << ": route point (" << p.x << ", " << p.y
                              << ") is close to a wall";
      EXPECT_GT(within_30, 0) << name << ": nothing within 30 m of (" << p.x << ", " << p.y << ")";
    }
  }
}

// Whether the closed segments ab and cd intersect (touching counts).
bool segments_cross(Point2 a, Point2 b, Point2 c, Point2 d) {
  const auto orient = [](Point2 p, Point2 q, Point2 r) {
    const double v = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    return (v > 0) - (v < 0);
  };
  const auto on = [](Point2 p, Point2 q, Point2 r) {  // r on segment pq, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) ||
         (o4 == 0 && on(c, d, b));
}

TEST(WorldTest, SegmentsCrossHelper) {
  EXPECT_TRUE(segments_cross({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_TRUE(segments_cross({0, 0}, {2, 0}, {1, 0}, {1, 5}));  // T junction
  EXPECT_FALSE(segments_cross({0, 0}, {2, 0}, {0, 1}, {2, 1}));
  EXPECT_FALSE(segments_cross({0, 0}, {1, 1}, {2, 2}, {3, 0}));
}

// No leg of any route passes through a wall (the ray sampling above could
// step over a thin wall between two samples).
TEST(WorldTest, NoRouteSegmentCrossesAWall) {
  for (const std::string& name : world_names()) {
    const World w = make_world(name);
    const auto& r = w.route();
    for (size_t i = 0; i < r.size(); ++i)
      for (const Segment& s : w.walls())
        EXPECT_FALSE(segments_cross(r[i], r[(i + 1) % r.size()], s.a, s.b))
            << name << ": route leg " << i << " crosses the wall (" << s.a.x << ", " << s.a.y
            << ")-(" << s.b.x << ", " << s.b.y << ")";
  }
}

double lap_length(const World& w) {
  double len = 0.0;
  const auto& r = w.route();
  for (size_t i = 0; i < r.size(); ++i) {
    const Point2 a = r[i], b = r[(i + 1) % r.size()];
    len += std::hypot(b.x - a.x, b.y - a.y);
  }
  return len;
}

// big-loop: a ring around a ~70 m x 40 m block; one lap is 200-240 m, the
// route is a closed loop that starts in the hall, heading east.
TEST(WorldTest, BigLoopIsALongRingStartingInTheHall) {
  const World w = make_world("big-loop");
  EXPECT_EQ(w.name(), "big-loop");
  EXPECT_GE(lap_length(w), 200.0);
  EXPECT_LE(lap_length(w), 240.0);
  const Point2 s = w.route()[0], next = w.route()[1];
  EXPECT_GT(next.x - s.x, 50.0);   // the first leg is the south corridor, eastwards
  EXPECT_NEAR(next.y, s.y, 1e-12);
  // In the hall the laser sees far to the south: more than 5 m of open floor,
  // unlike anywhere in the corridors (<= 3 m wide).
  EXPECT_GT(w.cast_ray(s, -kPi / 2, 30.0), 5.0);
  for (double x : {30.0, 45.0, 60.0, 75.0}) EXPECT_LT(w.cast_ray({x, s.y}, -kPi / 2, 30.0), 3.0);
}

}  // namespace
}  // namespace rbpf
