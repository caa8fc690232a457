// Ray casting against hand-placed walls, and sanity of the built-in worlds.
#include "sim/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/pose.h"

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
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(names.front(), "office");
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

// Closed: every ray from anywhere on the route hits a wall within 30 m.
// Clear: the route keeps at least 0.5 m from every wall (ray-sampled).
TEST(WorldTest, WorldsAreClosedAndRoutesAreClear) {
  for (const std::string& name : world_names()) {
    const World w = make_world(name);
    for (const Point2& p : route_samples(w)) {
      double nearest = kInf;
      for (int i = 0; i < 720; ++i) {
        const double d = w.cast_ray(p, i * kPi / 360, 30.0);
        ASSERT_TRUE(std::isfinite(d)) << name << ": ray " << i << " from (" << p.x << ", "
                                      << p.y << ") escapes";
        nearest = std::min(nearest, d);
      }
      EXPECT_GE(nearest, 0.5) << name << ": route point (" << p.x << ", " << p.y
                              << ") is close to a wall";
    }
  }
}

}  // namespace
}  // namespace rbpf
