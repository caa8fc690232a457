// CorrelativeMatcher on hand-built worlds: wall points sampled every 5 cm,
// a query made of the same points seen from a known pose.
#include "core/matching/correlative_matcher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rbpf {
namespace {

using Points = std::vector<Eigen::Vector2d>;

void wall(Points& out, double x0, double y0, double x1, double y1) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = static_cast<int>(len / 0.05);
  for (int i = 0; i <= n; ++i) {
    const double f = n ? static_cast<double>(i) / n : 0.0;
    out.emplace_back(x0 + f * (x1 - x0), y0 + f * (y1 - y0));
  }
}

// An irregular room, 12 m x 9 m, with a pillar and a recess: no symmetry.
Points room() {
  Points p;
  wall(p, 0, 0, 12, 0);
  wall(p, 12, 0, 12, 5);
  wall(p, 12, 5, 10, 5);
  wall(p, 10, 5, 10, 9);
  wall(p, 10, 9, 0, 9);
  wall(p, 0, 9, 0, 6);
  wall(p, 0, 6, -1.5, 6);
  wall(p, -1.5, 6, -1.5, 3);
  wall(p, -1.5, 3, 0, 3);
  wall(p, 0, 3, 0, 0);
  wall(p, 4, 3, 5, 3);  // pillar
  wall(p, 5, 3, 5, 4);
  wall(p, 5, 4, 4, 4);
  wall(p, 4, 4, 4, 3);
  return p;
}

// `world` seen from `pose`.
Points seen_from(const Points& world, const Pose2& pose) {
  Points out;
  for (const Eigen::Vector2d& w : world) {
    const Pose2 local = between(pose, {w.x(), w.y(), 0.0});
    out.emplace_back(local.x, local.y);
  }
  return out;
}

double max_abs_angle(double a, double b) { return std::fabs(normalize_angle(a - b)); }

TEST(CorrelativeMatcherTest, FindsAKnownOffsetOfFiveMetresAndTwentyDegrees) {
  const Points world = room();
  const Pose2 truth{6.0, 4.5, 0.3};
  // The prediction is 4 m / -3 m (5 m) and 20 degrees off the truth.
  const Pose2 guess{truth.x + 4.0, truth.y - 3.0, truth.theta + 20.0 * kPi / 180.0};
  CorrelativeMatcherParams params;
  const SearchWindow window{guess, 6.0, 0.4};
  const CorrelationGrid grid(world, params.resolution_m, params.blur_sigma_m,
                             correlation_levels(window.linear_m, params.resolution_m));
  const CorrelativeMatch m = correlative_search(grid, seen_from(world, truth), window, params);
  ASSERT_TRUE(m.found);
  EXPECT_TRUE(m.unique) << "second " << m.second_score << " of " << m.score;
  EXPECT_NEAR(truth.x, m.pose.x, 0.1);
  EXPECT_NEAR(truth.y, m.pose.y, 0.1);
  EXPECT_LT(max_abs_angle(truth.theta, m.pose.theta), 1.0 * kPi / 180.0);
  EXPECT_GT(m.score, 0.8);  // every point on a wall, to within half a cell
  // Branch and bound opened a small part of the window: 121 x 121 x ~180
  // poses x ~1000 points would be ~2.6e9 lookups.
  EXPECT_LT(m.evaluations, 300'000'000);
}

TEST(CorrelativeMatcherTest, AFeaturelessCorridorIsAmbiguous) {
  Points world;
  wall(world, -50, -1, 50, -1);
  wall(world, -50, 1, 50, 1);
  const Pose2 truth{0.0, 0.0, 0.0};
  Points query;
  for (const Eigen::Vector2d& p : seen_from(world, truth))
    if (std::fabs(p.x()) < 10.0) query.push_back(p);
  CorrelativeMatcherParams params;
  const SearchWindow window{{1.0, 0.3, 0.05}, 3.0, 0.1};
  const CorrelationGrid grid(world, params.resolution_m, params.blur_sigma_m,
                             correlation_levels(window.linear_m, params.resolution_m));
  const CorrelativeMatch m = correlative_search(grid, query, window, params);
  ASSERT_TRUE(m.found);  // it matches, anywhere along the corridor
  EXPECT_FALSE(m.unique);
  EXPECT_GE(m.second_score, params.uniqueness_ratio * m.score);
  EXPECT_NEAR(0.0, m.pose.y, 0.1);      // across the corridor it is constrained
  EXPECT_NEAR(0.0, m.pose.theta, 0.01);
}

TEST(CorrelativeMatcherTest, NoMatchIsANormalResult) {
  const Points world = room();
  Points elsewhere;  // a shape the room does not have: a 3 m circle
  for (int i = 0; i < 200; ++i)
    elsewhere.emplace_back(3.0 * std::cos(i * 0.0314), 3.0 * std::sin(i * 0.0314));
  CorrelativeMatcherParams params;
  params.min_score = 0.7;
  const SearchWindow window{{6.0, 4.5, 0.0}, 2.0, 0.2};
  const CorrelationGrid grid(world, params.resolution_m, params.blur_sigma_m,
                             correlation_levels(window.linear_m, params.resolution_m));
  const CorrelativeMatch m = correlative_search(grid, elsewhere, window, params);
  EXPECT_FALSE(m.found);
  EXPECT_FALSE(m.capped);
  EXPECT_FALSE(correlative_search(grid, {}, window, params).found);
}

TEST(CorrelativeMatcherTest, ASearchThatMeetsItsCapReportsNothing) {
  const Points world = room();
  CorrelativeMatcherParams params;
  params.max_evaluations = 1000;
  const SearchWindow window{{7.0, 4.0, 0.3}, 3.0, 0.3};
  const CorrelationGrid grid(world, params.resolution_m, params.blur_sigma_m,
                             correlation_levels(window.linear_m, params.resolution_m));
  const CorrelativeMatch m = correlative_search(grid, seen_from(world, {6.0, 4.5, 0.3}), window, params);
  EXPECT_TRUE(m.capped);
  EXPECT_FALSE(m.found);
}

// Branch and bound returns the exhaustive maximum over the discretised window.
TEST(CorrelativeMatcherTest, EqualsExhaustiveSearch) {
  const Points world = room();
  Points query;
  const Points all = seen_from(world, {3.0, 2.0, 0.0});
  for (size_t i = 0; i < all.size(); i += 7) query.push_back(all[i]);
  CorrelativeMatcherParams params;
  params.min_score = 0.05;
  params.max_evaluations = 1'000'000'000;
  const SearchWindow window{{3.3, 1.8, 0.0}, 0.8, 0.0};  // translations only: 17 x 17
  const CorrelationGrid grid(world, params.resolution_m, params.blur_sigma_m,
                             correlation_levels(window.linear_m, params.resolution_m));
  const CorrelativeMatch m = correlative_search(grid, query, window, params);
  ASSERT_TRUE(m.found);
  int64_t best = -1;
  for (int tx = -8; tx <= 8; ++tx)
    for (int ty = -8; ty <= 8; ++ty) {
      int64_t sum = 0;
      for (const Eigen::Vector2d& p : query)
        sum += grid.value(0, grid.cell_of(window.center.x + p.x()) + tx, grid.cell_of(window.center.y + p.y()) + ty);
      best = std::max(best, sum);
    }
  EXPECT_DOUBLE_EQ(static_cast<double>(best) / (255.0 * static_cast<double>(query.size())), m.score);
  EXPECT_NEAR(3.0, m.pose.x, 0.051);
  EXPECT_NEAR(2.0, m.pose.y, 0.051);
}

TEST(CorrelativeMatcherTest, MaxPooledLevelsBoundTheBase) {
  const CorrelationGrid grid(room(), 0.1, 0.1, 3);
  // Level h at (i, j) is the max of the base over [i, i + 2^h) x [j, j + 2^h).
  for (int i = -20; i < 140; i += 3)
    for (int j = -20; j < 100; j += 3) {
      int m = 0;
      for (int di = 0; di < 8; ++di)
        for (int dj = 0; dj < 8; ++dj) m = std::max(m, grid.value(0, i + di, j + dj));
      ASSERT_EQ(m, grid.value(3, i, j)) << i << "," << j;
    }
}

}  // namespace
}  // namespace rbpf
