// Beam score search: the build's path (SSE2, aarch64 NEON or scalar) and the
// scalar path give bit for bit the d² of the reference, on hand-built cases at cell and
// tile borders, on missing tiles and beams off the map, with odd beam counts,
// and on random maps and scans.
#include "core/matching/beam_score.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "beam_cases.h"
#include "core/map/grid_map.h"
#include "core/common/pose.h"
#include "core/map/scan_points.h"
#include "core/slam_config.h"
#include "room_world.h"

namespace rbpf {
namespace {

using test::beams_to;
using test::bits;
using test::frame_of;

constexpr double kDelta = 0.05;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Every path on the same input: the reference's bits for every beam.
void expect_same(const GridMap& map, const BeamFrame& f, const BeamWindow& w,
                 const std::vector<BeamPoint>& beams, const std::string& what) {
  std::vector<double> simd(beams.size(), -1.0), scalar(beams.size(), -2.0),
      reference(beams.size(), -3.0);
  beam_best_d2(map, f, w, beams.data(), beams.size(), simd.data());
  beam_best_d2_scalar(map, f, w, beams.data(), beams.size(), scalar.data());
  beam_best_d2_reference(map, f, w, beams.data(), beams.size(), reference.data());
  for (size_t i = 0; i < beams.size(); ++i) {
    EXPECT_EQ(reference[i], simd[i]) << what << ", beam " << i << " of " << beams.size();
    EXPECT_EQ(bits(reference[i]), bits(simd[i])) << what << ", beam " << i;
    EXPECT_EQ(bits(reference[i]), bits(scalar[i])) << what << ", scalar, beam " << i;
  }
}

TEST(BeamScoreTest, BuildUsesTheExpectedPath) {
#if RBPF_SIMD && defined(__SSE2__)
  EXPECT_STREQ("sse2", kBeamScoreIsa);
#elif RBPF_SIMD && defined(__ARM_NEON) && defined(__aarch64__)
  EXPECT_STREQ("neon", kBeamScoreIsa);
#else
  EXPECT_STREQ("scalar", kBeamScoreIsa);
#endif
  std::cout << "beam search path: " << kBeamScoreIsa << "\n";
}

TEST(BeamScoreTest, ScalarReferenceOnAHandBuiltCase) {
  // The reference itself: cell (20, 0) holds 1.0 and 1.02 (mean 1.01), so a
  // beam at 1.0 is 1 cm off: d² = 1e-4 up to the fixed-point mean (< 1 µm).
  GridMap map(kDelta);
  map.add_endpoint(1.0, 0.0);
  map.add_endpoint(1.02, 0.0);
  const std::vector<BeamPoint> beams = {{1.0, 0.0, 0, 0}, {3.0, 3.0, 0, 0}, {1.01, 0.0, 0, 0}};
  double d2[3];
  beam_best_d2_reference(map, {}, {}, beams.data(), beams.size(), d2);
  EXPECT_NEAR(1e-4, d2[0], 1e-7);
  EXPECT_EQ(kInf, d2[1]);  // nothing within the 3x3 window
  EXPECT_NEAR(0.0, d2[2], 1e-10);
  expect_same(map, {}, {}, beams, "hand-built");
  // A saturated count (hits = 65535) and negative means, in both lanes of a pair.
  for (int i = 0; i < 65600; ++i) map.add_endpoint(2.0 - 0.024, 1.0 - 0.024);
  map.add_endpoint(2.05 - 0.02, 1.0);
  const std::vector<BeamPoint> near = {{1.99, 1.0, 0, 0}, {2.0, 0.99, 0, 0}, {2.02, 1.01, 0, 0}};
  expect_same(map, {}, {}, near, "saturated");
}

TEST(BeamScoreTest, EveryBeamCountUpToTwoVectorsAndOdd) {
  GridMap map(kDelta);
  for (int i = -10; i <= 10; ++i) map.add_endpoint(1.0 + 0.003 * i, 0.05 * i);
  std::vector<BeamPoint> all;
  for (int i = -12; i <= 12; ++i) all.push_back({1.01, 0.051 * i, 0.9, 0.05 * i});
  for (size_t n = 0; n <= all.size(); ++n)
    expect_same(map, {}, {}, std::vector<BeamPoint>(all.begin(), all.begin() + n),
                "n = " + std::to_string(n));
}

TEST(BeamScoreTest, CellAndTileBorders) {
  // Endpoints at and next to cell borders (floor of exact halves, negative
  // coordinates) and windows crossing tile borders in one lane of a pair but
  // not the other, around the tile corners of cell 0.
  GridMap map(kDelta);
  for (int ix = -40; ix <= 40; ++ix)
    for (int iy = -40; iy <= 40; ++iy)
      if ((ix * 7 + iy * 3) % 4 != 0) map.add_endpoint(ix * kDelta + 0.004 * (ix % 5), iy * kDelta);
  std::vector<std::pair<double, double>> points;
  for (int ix = -34; ix <= 34; ++ix) {
    for (const double off : {-0.5, -0.5 + 1e-12, -0.3, 0.0, 0.3, 0.5 - 1e-12, 0.5}) {
      points.push_back({(ix + off) * kDelta, (ix % 7) * kDelta});
      points.push_back({(ix % 9) * kDelta + 0.01, (ix + off) * kDelta});
    }
  }
  for (const int k : {0, 1, 2, 3, 7, 8}) {
    BeamWindow w;
    w.kernel_size = k;
    const std::string what = "borders, k = " + std::to_string(k);
    expect_same(map, {}, w, beams_to({}, points), what);
    const BeamFrame turned = frame_of({0.31, -0.17, 0.7});
    expect_same(map, turned, w, beams_to(turned, points), what + ", turned");
  }
}

TEST(BeamScoreTest, WindowsAcrossTileCornersNextToMissingTiles) {
  // One written tile (cells 0-15 on both axes) and its diagonal neighbour
  // (16-31): every window that straddles their borders reads some cells from
  // tiles never written. A beam ending exactly on a cell's mean has d² = 0
  // (up to the fixed-point mean), one ending a cell beyond the written tiles
  // still finds the border cell, 5 cm away.
  constexpr int kT = GridMap::kTileSize;
  const GridMap map = test::diagonal_tiles_map(kDelta);
  std::vector<std::pair<double, double>> points = test::diagonal_tiles_points(kDelta);
  const BeamFrame f{};
  const std::vector<BeamPoint> beams = beams_to(f, points);
  expect_same(map, f, {}, beams, "tile corners");
  std::vector<double> d2(beams.size());
  beam_best_d2(map, f, {}, beams.data(), beams.size(), d2.data());
  auto at = [&](int ix, int iy) { return d2[static_cast<size_t>((ix + 2) * (2 * kT + 4) + iy + 2)]; };
  EXPECT_NEAR(0.0, at(kT - 1, kT - 1), 1e-10);             // a tile's corner cell
  EXPECT_NEAR(0.0, at(0, kT - 1), 1e-10);
  EXPECT_NEAR(kDelta * kDelta, at(-1, 5), 1e-9);           // outside, next to the tile
  EXPECT_NEAR(kDelta * kDelta, at(kT, 3), 1e-9);           // in a tile never written
  EXPECT_EQ(kInf, at(-2, 5));                              // nothing within the window
  EXPECT_NEAR(2 * 0.01 * 0.01, at(kT, kT), 1e-7);  // the diagonal tile's corner (fixed-point mean)
}

TEST(BeamScoreTest, MissingTilesAndBeamsOffTheMap) {
  // Two blocks of tiles far apart: the index spans the gap, whose tiles are
  // null, and beams also end far outside the index on every side.
  GridMap map(kDelta);
  for (int i = 0; i < 200; ++i) {
    map.add_endpoint(0.1 + 0.01 * i, 0.3);
    map.add_endpoint(-20.0 + 0.01 * i, 15.0);
  }
  std::vector<std::pair<double, double>> points;
  for (int i = 0; i < 101; ++i) {
    const double t = i / 100.0;
    points.push_back({0.1 + 2.0 * t, 0.3 + 0.02 * (i % 3 - 1)});  // on the first block
    points.push_back({-20.0 + 2.0 * t, 15.0});                     // on the second
    points.push_back({-10.0 + t, 7.5});                            // in the gap
    points.push_back({-500.0 - 30 * t, 400.0 * t});                // off the map
    points.push_back({300.0 * t, -700.0});
  }
  for (const bool check : {false, true}) {
    BeamWindow w;
    w.free_cell_check = check;
    std::vector<BeamPoint> beams = beams_to({}, points);
    expect_same(map, {}, w, beams, check ? "free check" : "no check");
    beams.pop_back();
    expect_same(map, {}, w, beams, "odd count");
  }
  const GridMap empty(kDelta);
  expect_same(empty, {}, {}, beams_to({}, points), "empty map");
}

TEST(BeamScoreTest, RandomMapsAndScans) {
  std::mt19937_64 rng(20240607);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    GridMap map(kDelta);
    // Walls plus clutter; repeated hits give means away from the centres.
    const double span = 2.0 + 6.0 * (trial % 4);
    for (int j = 0; j < 1500; ++j) {
      const double a = span * u(rng);
      map.add_endpoint(a, span * 0.5 + 0.01 * u(rng));
      map.add_endpoint(-span * 0.3 + 0.01 * u(rng), a);
      map.add_endpoint(span * u(rng), span * u(rng));
    }
    const Pose2 laser{span * 0.3 * u(rng), span * 0.3 * u(rng), kPi * u(rng)};
    const BeamFrame f = frame_of(laser);
    std::vector<BeamPoint> beams;
    const int n = 1 + trial * 13 % 400;
    for (int j = 0; j < n; ++j) {
      const double r = span * 1.3 * (0.5 + 0.5 * u(rng)), a = kPi * u(rng);
      beams.push_back({r * std::cos(a), r * std::sin(a), 0.95 * r * std::cos(a),
                       0.95 * r * std::sin(a)});
    }
    BeamWindow w;
    w.kernel_size = trial % 3;
    w.free_cell_check = trial % 5 == 4;
    expect_same(map, f, w, beams, "trial " + std::to_string(trial));
  }
}

TEST(BeamScoreTest, RoomScanAroundTheTruePose) {
  // A 360-beam scan of the test room mapped from the true pose, then scored
  // from nearby poses, as the hill climber does.
  SlamConfig config;
  config.max_range_m = 20.0;
  config.usable_range_m = 20.0;
  config.delta_m = kDelta;
  const Pose2 truth{-1.2, 0.7, 0.3};
  const ScanPoints scan = make_scan_points(test::room_scan(truth, 0.0), config, config);
  GridMap map(kDelta);
  const BeamFrame tf = frame_of(truth);
  for (const BeamPoint& b : scan.hits)
    map.add_endpoint(tf.x + tf.c * b.x - tf.s * b.y, tf.y + tf.s * b.x + tf.c * b.y);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Pose2 p{truth.x + 0.1 * u(rng), truth.y + 0.1 * u(rng), truth.theta + 0.05 * u(rng)};
    expect_same(map, frame_of(p), {}, scan.matched, "pose " + std::to_string(i));
  }
}

}  // namespace
}  // namespace rbpf
