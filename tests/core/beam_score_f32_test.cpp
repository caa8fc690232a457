// Beam score search in single precision (core/beam_score_f32.h): the build's
// path (NEON on armhf, under qemu in tools/cross-test.sh) gives its scalar
// twin's bits on every beam count, at cell and tile borders, next to missing
// tiles and off the map, on random maps and scans; it agrees with the double
// search to float rounding; and it scores the same far from the origin.
#include "core/beam_score_f32.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/beam_score.h"
#include "core/grid_map.h"
#include "core/pose.h"

namespace rbpf {
namespace {

constexpr double kDelta = 0.05;

uint32_t bits(float v) {
  uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

BeamFrame frame_of(const Pose2& laser) {
  return {laser.x, laser.y, std::cos(laser.theta), std::sin(laser.theta)};
}

std::vector<float> f32(const GridMap& map, const BeamFrame& f, const std::vector<BeamPoint>& beams) {
  std::vector<float> out(beams.size(), -1.0f);
  beam_best_d2_f32(map, f, beams.data(), beams.size(), out.data());
  return out;
}

// The build's path and the scalar twin, bit for bit.
void expect_twins(const GridMap& map, const BeamFrame& f, const std::vector<BeamPoint>& beams,
                  const std::string& what) {
  const std::vector<float> vec = f32(map, f, beams);
  std::vector<float> scalar(beams.size(), -2.0f);
  beam_best_d2_f32_scalar(map, f, beams.data(), beams.size(), scalar.data());
  for (size_t i = 0; i < beams.size(); ++i)
    ASSERT_EQ(bits(scalar[i]), bits(vec[i])) << what << ", beam " << i << " of " << beams.size()
                                             << ": " << scalar[i] << " vs " << vec[i];
}

// The double search's d² and the float one's, beam by beam: equal to float
// rounding except for beams within rounding of a cell border, which may take
// the neighbouring cell (at most 1 in 200 unless `anywhere`, for beams put on
// the borders on purpose). Returns the beams that took another cell.
size_t expect_close_to_double(const GridMap& map, const BeamFrame& f,
                              const std::vector<BeamPoint>& beams, const std::string& what,
                              bool on_borders = false) {
  const std::vector<float> single = f32(map, f, beams);
  std::vector<double> dbl(beams.size());
  beam_best_d2(map, f, {}, beams.data(), beams.size(), dbl.data());
  size_t other_cell = 0;
  for (size_t i = 0; i < beams.size(); ++i) {
    if (std::isinf(dbl[i]) || std::isinf(single[i])) {
      other_cell += std::isinf(dbl[i]) != std::isinf(single[i]);
      continue;
    }
    // |Δd²| <= 2 d |Δd| + |Δd|², |Δd| ~ 1e-7 relative to the beam's length.
    const double tolerance = 1e-9 + 4e-6 * std::sqrt(dbl[i]) * (1.0 + std::hypot(beams[i].x, beams[i].y));
    if (std::fabs(dbl[i] - single[i]) > tolerance) ++other_cell;
  }
  if (!on_borders) {
    EXPECT_LE(other_cell, beams.size() / 200 + 1) << what;
  }
  return other_cell;
}

std::vector<BeamPoint> beams_to(const BeamFrame& f, const std::vector<std::pair<double, double>>& w) {
  std::vector<BeamPoint> beams;
  for (const auto& [x, y] : w) {
    const double dx = x - f.x, dy = y - f.y;
    const double bx = f.c * dx + f.s * dy, by = -f.s * dx + f.c * dy;
    beams.push_back({bx, by, 0.9 * bx, 0.9 * by});
  }
  return beams;
}

TEST(BeamScoreF32Test, BuildUsesTheExpectedPath) {
#if RBPF_SIMD && defined(__ARM_NEON)
  EXPECT_STREQ("neon", kBeamScoreF32Isa);
#else
  EXPECT_STREQ("scalar", kBeamScoreF32Isa);
#endif
#if defined(__arm__) && !defined(__aarch64__)
  EXPECT_TRUE(kMatchInSinglePrecision);
#else
  EXPECT_FALSE(kMatchInSinglePrecision);
#endif
  std::cout << "float beam search path: " << kBeamScoreF32Isa
            << (kMatchInSinglePrecision ? " (the scan matcher's)" : " (not the scan matcher's: double)") << "\n";
}

TEST(BeamScoreF32Test, OneBeamOnACellMeanByHand) {
  // Cell (20, 0) holds 1.0 and 1.02: mean 1.01. A beam ending at 1.0 is 1 cm
  // off: d² = 1e-4 m² up to the fixed-point mean and float rounding.
  GridMap map(kDelta);
  map.add_endpoint(1.0, 0.0);
  map.add_endpoint(1.02, 0.0);
  const std::vector<float> d2 = f32(map, {}, {{1.0, 0.0, 0.9, 0.0}, {1.01, 0.0, 0.9, 0.0}, {5.0, 5.0, 4.0, 4.0}});
  EXPECT_NEAR(1e-4, d2[0], 1e-8);  // the mean is kept to 0.4 µm: d² to 2 x 0.01 x 0.4e-6
  EXPECT_NEAR(0.0, d2[1], 1e-12);
  EXPECT_EQ(std::numeric_limits<float>::infinity(), d2[2]);  // nothing within its window
}

TEST(BeamScoreF32Test, EveryBeamCountUpToThreeVectorsAndOdd) {
  GridMap map(kDelta);
  for (int i = -10; i <= 10; ++i) map.add_endpoint(1.0 + 0.003 * i, 0.05 * i);
  std::vector<BeamPoint> all;
  for (int i = -7; i <= 7; ++i) all.push_back({1.01, 0.051 * i, 0.9, 0.05 * i});
  for (size_t n = 0; n <= all.size(); ++n)
    expect_twins(map, {}, std::vector<BeamPoint>(all.begin(), all.begin() + n), "n = " + std::to_string(n));
  std::vector<BeamPoint> many;  // across blocks of 64
  for (int i = 0; i < 131; ++i) many.push_back({1.0 + 0.0007 * i, 0.004 * i - 0.25, 0.9, 0.0});
  expect_twins(map, frame_of({0.01, -0.02, 0.03}), many, "131 beams");
}

TEST(BeamScoreF32Test, CellAndTileBordersAndMissingTiles) {
  GridMap map(kDelta);
  for (int ix = -40; ix <= 40; ++ix)
    for (int iy = -40; iy <= 40; ++iy)
      if ((ix * 7 + iy * 3) % 4 != 0) map.add_endpoint(ix * kDelta + 0.004 * (ix % 5), iy * kDelta);
  for (int i = 0; i < 200; ++i) map.add_endpoint(-20.0 + 0.01 * i, 15.0);  // a far block: a gap between
  std::vector<std::pair<double, double>> points;
  for (int ix = -44; ix <= 44; ++ix)
    for (const double off : {-0.5, -0.5 + 1e-7, -0.3, 0.0, 0.3, 0.5 - 1e-7, 0.5}) {
      points.push_back({(ix + off) * kDelta, (ix % 7) * kDelta});
      points.push_back({(ix % 9) * kDelta + 0.01, (ix + off) * kDelta});
    }
  for (int i = 0; i < 40; ++i) {
    points.push_back({-10.0 + 0.1 * i, 7.5});          // in the gap
    points.push_back({-500.0 - 30.0 * i, 40.0 * i});  // off the map
  }
  for (const Pose2& laser : {Pose2{}, Pose2{0.31, -0.17, 0.7}, Pose2{-0.025, 0.025, -2.9}}) {
    const BeamFrame f = frame_of(laser);
    expect_twins(map, f, beams_to(f, points), "borders");
    const size_t other = expect_close_to_double(map, f, beams_to(f, points), "borders", true);
    std::cout << other << " of " << points.size() << " beams on or next to cell borders took another cell\n";
  }
}

TEST(BeamScoreF32Test, RandomMapsAndScans) {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  size_t other = 0, total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    GridMap map(kDelta);
    const double span = 2.0 + 6.0 * (trial % 4);
    for (int j = 0; j < 1500; ++j) {
      const double a = span * u(rng);
      map.add_endpoint(a, span * 0.5 + 0.01 * u(rng));
      map.add_endpoint(-span * 0.3 + 0.01 * u(rng), a);
      map.add_endpoint(span * u(rng), span * u(rng));
    }
    const BeamFrame f = frame_of({span * 0.3 * u(rng), span * 0.3 * u(rng), kPi * u(rng)});
    std::vector<BeamPoint> beams;
    const int n = 1 + trial * 13 % 400;
    for (int j = 0; j < n; ++j) {
      const double r = span * 1.3 * (0.5 + 0.5 * u(rng)), a = kPi * u(rng);
      beams.push_back({r * std::cos(a), r * std::sin(a), 0.95 * r * std::cos(a), 0.95 * r * std::sin(a)});
    }
    expect_twins(map, f, beams, "trial " + std::to_string(trial));
    other += expect_close_to_double(map, f, beams, "trial " + std::to_string(trial));
    total += beams.size();
  }
  std::cout << other << " of " << total << " beams took another cell than in double\n";
}

// 1e7 m from the origin in x and -1e7 in y (2e8 cells): the same map and
// beams give the same d² to ~1e-9 m². Computed in the world frame, a float
// would be 1 m coarse there.
TEST(BeamScoreF32Test, FarFromTheOriginAsAtTheOrigin) {
  constexpr double kFar = 1e7;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  GridMap near_map(kDelta), far_map(kDelta);
  for (int j = 0; j < 2000; ++j) {
    const double x = 4.0 * u(rng), y = (j % 2 ? 3.0 : -2.0) + 0.01 * u(rng);
    near_map.add_endpoint(x, y);
    far_map.add_endpoint(kFar + x, -kFar + y);
  }
  const Pose2 laser{0.37, 0.21, 0.4};
  const BeamFrame near = frame_of(laser), far = frame_of({kFar + laser.x, -kFar + laser.y, laser.theta});
  std::vector<std::pair<double, double>> on_walls;  // endpoints on and near the walls
  for (int j = 0; j < 300; ++j) on_walls.push_back({3.5 * u(rng), (j % 2 ? 3.0 : -2.0) + 0.04 * u(rng)});
  const std::vector<BeamPoint> beams = beams_to(near, on_walls);
  const std::vector<float> a = f32(near_map, near, beams), b = f32(far_map, far, beams);
  size_t matched = 0;
  for (size_t i = 0; i < beams.size(); ++i) {
    ASSERT_EQ(std::isinf(a[i]), std::isinf(b[i])) << "beam " << i;
    if (std::isinf(a[i])) continue;
    ++matched;
    EXPECT_NEAR(a[i], b[i], 1e-8 + 1e-5 * a[i]) << "beam " << i;
  }
  EXPECT_GT(matched, 250u);
  expect_twins(far_map, far, beams, "far");
}

}  // namespace
}  // namespace rbpf
