// The single-precision beam search (core/matching/beam_score_f32.h): the build's path
// (NEON on armhf) equals the scalar float twin bit for bit on hand-built cases
// at cell and tile borders, on missing tiles, beams off the map, every beam
// count up to 37, subnormal frames and random maps; it agrees with the double
// search to float rounding (a few ulps of the beam's length); and a map 1e7 m
// from the origin scores as the same map at the origin does.
#include "core/matching/beam_score_f32.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "beam_cases.h"
#include "core/matching/beam_score.h"
#include "core/map/grid_map.h"
#include "core/common/pose.h"
#include "core/map/scan_points.h"

namespace rbpf {
namespace {

using test::beams_to;
using test::bits;
using test::frame_of;

constexpr double kDelta = 0.05;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The float search's d² for `beams`: the build's path, and the twin's into `twin`.
std::vector<double> search_f32(const GridMap& map, const BeamFrame& f,
                               const std::vector<BeamPoint>& beams,
                               std::vector<double>* twin = nullptr) {
  std::vector<BeamPointF> cells(beams.size());
  beams_in_cells(beams.data(), beams.size(), map.delta_m(), cells.data());
  const BeamFrameF32 local = beam_frame_f32(map, f);
  std::vector<double> out(beams.size(), -1.0);
  beam_best_d2_f32(map, local, cells.data(), cells.size(), out.data());
  if (twin) {
    twin->assign(beams.size(), -2.0);
    beam_best_d2_f32_scalar(map, local, cells.data(), cells.size(), twin->data());
  }
  return out;
}

// The build's path and the scalar twin: the same bits for every beam.
void expect_twins(const GridMap& map, const BeamFrame& f, const std::vector<BeamPoint>& beams,
                  const std::string& what) {
  std::vector<double> twin;
  const std::vector<double> path = search_f32(map, f, beams, &twin);
  for (size_t i = 0; i < beams.size(); ++i)
    ASSERT_EQ(bits(twin[i]), bits(path[i]))
        << what << ", beam " << i << " of " << beams.size() << ": " << path[i] << " vs " << twin[i];
}

TEST(BeamScoreF32Test, BuildUsesTheExpectedPath) {
#if RBPF_SIMD && defined(__ARM_NEON) && !defined(__aarch64__)
  EXPECT_STREQ("neon", kBeamScoreF32Isa);
  EXPECT_TRUE(kMatchInSinglePrecision);
#else
  EXPECT_STREQ("scalar", kBeamScoreF32Isa);
  EXPECT_FALSE(kMatchInSinglePrecision);
#endif
  std::cout << "float beam search path: " << kBeamScoreF32Isa
            << (kMatchInSinglePrecision ? " (the scan matcher's)" : " (not the scan matcher's)")
            << "\n";
}

TEST(BeamScoreF32Test, CoversTheDefaultWindowOnly) {
  EXPECT_TRUE(beam_f32_covers({1, false}));
  EXPECT_FALSE(beam_f32_covers({1, true}));
  EXPECT_FALSE(beam_f32_covers({0, false}));
  EXPECT_FALSE(beam_f32_covers({2, false}));
}

TEST(BeamScoreF32Test, InPlaceLoadsStayInTheirTile) {
  // Where the NEON path loads a window in place (three rows of four cells
  // from the cell (lx - 1, ly - 1) on), every cell it reads is one of the
  // tile's 256; the window's own nine cells are too. The only such window
  // whose fourth cell would not be, (14, 14), is loaded across instead.
  constexpr int kT = GridMap::kTileSize;
  int in_place = 0;
  for (int lx = 0; lx < kT; ++lx)
    for (int ly = 0; ly < kT; ++ly) {
      if (!beam_f32_window_in_place(lx, ly)) continue;
      ++in_place;
      EXPECT_TRUE(lx >= 1 && lx <= kT - 2 && ly >= 1 && ly <= kT - 2) << lx << ", " << ly;
      const int first = (ly - 1) * kT + lx - 1, last = (ly + 1) * kT + lx - 1 + 3;
      EXPECT_GE(first, 0) << lx << ", " << ly;
      EXPECT_LT(last, kT * kT) << lx << ", " << ly;
    }
  EXPECT_EQ((kT - 2) * (kT - 2) - 1, in_place);
}

TEST(BeamScoreF32Test, HandBuiltCase) {
  // Cell (20, 0) holds 1.0 and 1.02 (mean 1.01): a beam at 1.0 is 1 cm off,
  // d² = 1e-4 up to the fixed-point mean (< 1 µm) and float rounding.
  GridMap map(kDelta);
  map.add_endpoint(1.0, 0.0);
  map.add_endpoint(1.02, 0.0);
  const std::vector<BeamPoint> beams = {{1.0, 0.0, 0, 0}, {3.0, 3.0, 0, 0}, {1.01, 0.0, 0, 0},
                                        {1.06, 0.05, 0, 0}};
  const std::vector<double> d2 = search_f32(map, {}, beams);
  EXPECT_NEAR(1e-4, d2[0], 1e-7);
  EXPECT_EQ(kInf, d2[1]);  // nothing within the 3x3 window
  EXPECT_NEAR(0.0, d2[2], 1e-10);
  EXPECT_NEAR(0.05 * 0.05 + 0.05 * 0.05, d2[3], 1e-7);  // the window's corner cell
  expect_twins(map, {}, beams, "hand-built");
}

TEST(BeamScoreF32Test, EveryBeamCountUpTo37) {
  // 0-3 beams take the tail only; 4-7 one vector and a tail; blocks of 8.
  GridMap map(kDelta);
  for (int i = -12; i <= 12; ++i) map.add_endpoint(1.0 + 0.003 * i, 0.05 * i);
  std::vector<BeamPoint> all;
  for (int i = -18; i <= 18; ++i) all.push_back({1.01, 0.051 * i, 0.9, 0.05 * i});
  std::vector<double> full = search_f32(map, {}, all);
  for (size_t n = 0; n <= all.size(); ++n) {
    const std::vector<BeamPoint> some(all.begin(), all.begin() + n);
    expect_twins(map, {}, some, "n = " + std::to_string(n));
    const std::vector<double> d2 = search_f32(map, {}, some);
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(bits(full[i]), bits(d2[i])) << "n = " << n;
  }
}

TEST(BeamScoreF32Test, CellAndTileBorders) {
  // Endpoints at and next to cell borders and windows across tile borders (in
  // x, in y, at corners, and with a row's fourth cell at a tile's last cell).
  GridMap map(kDelta);
  for (int ix = -40; ix <= 40; ++ix)
    for (int iy = -40; iy <= 40; ++iy)
      if ((ix * 7 + iy * 3) % 4 != 0) map.add_endpoint(ix * kDelta + 0.004 * (ix % 5), iy * kDelta);
  std::vector<std::pair<double, double>> points;
  for (int ix = -34; ix <= 34; ++ix)
    for (int iy = -34; iy <= 34; iy += 3)
      for (const double off : {-0.5, -0.5 + 1e-7, -0.3, 0.0, 0.3, 0.5 - 1e-7, 0.5})
        points.push_back({(ix + off) * kDelta, (iy + 0.1 * off) * kDelta});
  for (const Pose2& laser : {Pose2{0, 0, 0}, Pose2{0.31, -0.17, 0.7}, Pose2{-1.0, 2.0, -2.9}}) {
    const BeamFrame f = frame_of(laser);
    expect_twins(map, f, beams_to(f, points), "borders");
  }
}

TEST(BeamScoreF32Test, MissingTilesBeamsOffTheMapAndAnEmptyMap) {
  constexpr int kT = GridMap::kTileSize;
  const GridMap map = test::diagonal_tiles_map(kDelta);
  std::vector<std::pair<double, double>> points = test::diagonal_tiles_points(kDelta);
  for (int i = 0; i < 40; ++i) points.push_back({-500.0 - 30 * i, 400.0 * i});
  const std::vector<BeamPoint> beams = beams_to({}, points);
  expect_twins(map, {}, beams, "tiles");
  const std::vector<double> d2 = search_f32(map, {}, beams);
  auto at = [&](int ix, int iy) { return d2[static_cast<size_t>((ix + 2) * (2 * kT + 4) + iy + 2)]; };
  EXPECT_NEAR(0.0, at(kT - 1, kT - 1), 1e-10);    // a tile's corner cell
  EXPECT_NEAR(kDelta * kDelta, at(-1, 5), 1e-9);  // outside, next to the tile
  EXPECT_NEAR(kDelta * kDelta, at(kT, 3), 1e-9);  // in a tile never written
  EXPECT_EQ(kInf, at(-2, 5));                     // nothing within the window
  EXPECT_EQ(kInf, d2.back());                     // off the map
  const GridMap empty(kDelta);
  for (const double v : search_f32(empty, {}, beams)) EXPECT_EQ(kInf, v);
  expect_twins(empty, {}, beams, "empty map");
}

TEST(BeamScoreF32Test, SubnormalFrameAndTinyBeams) {
  // A laser a subnormal float's distance from its cell centre, a heading
  // whose cosine is ~1e-17, and beams of ~1e-30 cells: intermediates that
  // ARMv7 NEON flushes to zero (and the twin with it). The outputs agree.
  GridMap map(kDelta);
  for (int i = -20; i <= 20; ++i) map.add_endpoint(0.05 * i, 0.0), map.add_endpoint(0.0, 0.05 * i);
  std::vector<BeamPoint> beams;
  for (int i = -20; i <= 20; ++i) {
    beams.push_back({1e-40 * i, 0.05 * i, 0, 0});
    beams.push_back({0.05 * i + 1e-39, 1e-31, 0, 0});
  }
  for (const BeamFrame& f : {BeamFrame{1e-41, -1e-40, 1.0, 0.0}, BeamFrame{0.0, 0.0, 6e-17, 1.0},
                             BeamFrame{2.5e-3, 0.0, -1.0, 1e-38}}) {
    expect_twins(map, f, beams, "subnormals");
  }
}

// A map of walls and clutter around (x0, y0) [m], the same cells wherever it is.
GridMap random_map(std::mt19937_64& rng, double x0, double y0, double span) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  GridMap map(kDelta);
  for (int j = 0; j < 1500; ++j) {
    const double a = span * u(rng);
    const double jitter = 0.02 * u(rng);
    switch (j % 4) {
      case 0: map.add_endpoint(x0 + a, y0 + span + jitter); break;
      case 1: map.add_endpoint(x0 - span + jitter, y0 + a); break;
      case 2: map.add_endpoint(x0 + a, y0 + 0.5 * a + jitter); break;
      default: map.add_endpoint(x0 + span * u(rng), y0 + span * u(rng)); break;
    }
  }
  return map;
}

// Beams from `laser` to points near the map's cells.
std::vector<BeamPoint> random_beams(std::mt19937_64& rng, const BeamFrame& f, double x0,
                                    double y0, double span, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::pair<double, double>> points;
  for (int i = 0; i < n; ++i) points.push_back({x0 + 1.1 * span * u(rng), y0 + 1.1 * span * u(rng)});
  return beams_to(f, points);
}

TEST(BeamScoreF32Test, RandomMapsTwinsAndTheDoubleSearch) {
  // Against the double search: where both take the same window (the endpoint
  // further than 1e-4 cell from a cell border), d² within float rounding.
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  size_t compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const double span = 2.0 + 6.0 * (trial % 4);
    const GridMap map = random_map(rng, 0.0, 0.0, span);
    const BeamFrame f = frame_of({span * u(rng), span * u(rng), 3.0 * u(rng)});
    const std::vector<BeamPoint> beams = random_beams(rng, f, 0.0, 0.0, span, 301 + trial);
    expect_twins(map, f, beams, "trial " + std::to_string(trial));
    const std::vector<double> d2 = search_f32(map, f, beams);
    std::vector<double> ref(beams.size());
    beam_best_d2(map, f, {}, beams.data(), beams.size(), ref.data());
    for (size_t i = 0; i < beams.size(); ++i) {
      const double ex = (f.x + f.c * beams[i].x - f.s * beams[i].y) / kDelta;
      const double ey = (f.y + f.s * beams[i].x + f.c * beams[i].y) / kDelta;
      const auto border = [](double v) { return std::fabs(v - std::floor(v) - 0.5) < 1e-4; };
      if (border(ex) || border(ey)) continue;
      ++compared;
      if (ref[i] == kInf) {
        ASSERT_EQ(kInf, d2[i]) << "trial " << trial << ", beam " << i;
        continue;
      }
      // As distances: a float's 24 bits of the endpoint, some ulps of its
      // distance from the laser's cell (6e-8 of it each).
      const double length_m = std::hypot(beams[i].x, beams[i].y) + kDelta;
      ASSERT_NEAR(std::sqrt(ref[i]), std::sqrt(d2[i]), 4e-7 * length_m)
          << "trial " << trial << ", beam " << i;
    }
  }
  EXPECT_GT(compared, 9000u);
}

TEST(BeamScoreF32Test, AMap1e7MetresFromTheOriginScoresAsAtTheOrigin) {
  // The same cells (the offset is a whole number of tiles) and the same
  // laser relative to them: the d² differ only by what double coordinates
  // lose at 1e7 m (~2e-9 m: a cell mean's last fixed-point unit, 0.8 µm, and
  // the frame's rounding), not by a float's 1 m there. Compared as distances.
  constexpr double kTileM = GridMap::kTileSize * kDelta;
  const double offset_m = std::round(1e7 / kTileM) * kTileM;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_m = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    const double span = 3.0 + 4.0 * trial;
    std::mt19937_64 same = rng;
    const GridMap here = random_map(same, 0.0, 0.0, span);
    const GridMap far = random_map(rng, offset_m, -offset_m, span);
    const Pose2 laser{span * u(rng), span * u(rng), 3.0 * u(rng)};
    const BeamFrame f_here = frame_of(laser);
    const BeamFrame f_far = frame_of({laser.x + offset_m, laser.y - offset_m, laser.theta});
    // The same beams (laser frame) on both, ending around the walls.
    std::vector<std::pair<double, double>> points;
    for (int i = 0; i < 400; ++i) {
      const double a = span * u(rng), off = 0.06 * u(rng);
      points.push_back(i % 2 ? std::make_pair(a, span + off) : std::make_pair(-span + off, a));
    }
    const std::vector<BeamPoint> beams = beams_to(f_here, points);
    const std::vector<double> a = search_f32(here, f_here, beams);
    const std::vector<double> b = search_f32(far, f_far, beams);
    expect_twins(far, f_far, beams, "far, trial " + std::to_string(trial));
    int same_window = 0;
    for (size_t i = 0; i < beams.size(); ++i) {
      ASSERT_EQ(a[i] == kInf, b[i] == kInf) << "trial " << trial << ", beam " << i;
      if (a[i] == kInf) continue;
      ++same_window;
      worst_m = std::max(worst_m, std::fabs(std::sqrt(a[i]) - std::sqrt(b[i])));
    }
    EXPECT_GT(same_window, 200) << "trial " << trial;
  }
  std::cout << "1e7 m from the origin: distances within " << worst_m << " m of the origin's\n";
  EXPECT_LT(worst_m, 5e-6);
}

}  // namespace
}  // namespace rbpf
