// ScanMatcher: the endpoint score and likelihood on hand-built maps, the
// kernel and free-cell rules, and the hill climber recovering a known pose.
//
// The maps are made of endpoints placed exactly on cell centres (so every
// cell mean is its centre), and the scans are either written by hand or ray
// cast analytically against the same walls from a known pose.
#include "core/matching/scan_matcher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/map/grid_map.h"
#include "core/common/laser_scan.h"
#include "core/common/pose.h"
#include "core/map/scan_points.h"
#include "core/slam_config.h"

namespace rbpf {
namespace {

constexpr double kDelta = 0.05;

// Scan points from laser-frame endpoints (free-check points at the laser, which
// matters only with free_cell_check).
ScanPoints points_of(const std::vector<std::pair<double, double>>& endpoints,
                     const Pose2& laser_offset = {}) {
  ScanPoints p;
  p.laser_offset = laser_offset;
  for (const auto& [x, y] : endpoints) p.hits.push_back({x, y, 0.0, 0.0});
  p.matched = p.hits;
  return p;
}

SlamConfig sensor_config() {
  SlamConfig c;
  c.max_range_m = 20.0;
  c.usable_range_m = 20.0;
  c.delta_m = kDelta;
  return c;
}

// ---------------------------------------------------------------------------
// Beam score and likelihood on single cells.

TEST(ScanMatcherTest, BeamOnACellMeanScoresOne) {
  GridMap map(kDelta);
  map.add_endpoint(1.0, 0.0);  // cell (20, 0), mean at its centre
  map.add_endpoint(0.0, 1.5);  // cell (0, 30)
  const ScanMatcher m(ScanMatcherOptions{});
  // From the origin, two beams ending exactly on the two means: d = 0 for both,
  // score = 2 exp(0) = 2, log-likelihood = 0.
  const ScoreAndLikelihood r =
      m.score_and_likelihood(map, {0, 0, 0}, points_of({{1.0, 0.0}, {0.0, 1.5}}));
  EXPECT_DOUBLE_EQ(2.0, r.score);
  EXPECT_DOUBLE_EQ(0.0, r.log_likelihood);
  EXPECT_EQ(2, r.matched_beams);
  EXPECT_DOUBLE_EQ(2.0, m.score(map, {0, 0, 0}, points_of({{1.0, 0.0}, {0.0, 1.5}})));
}

TEST(ScanMatcherTest, BeamScoreFallsWithTheDistanceToTheMean) {
  GridMap map(kDelta);
  map.add_endpoint(1.0, 0.0);
  ScanMatcherOptions params;
  params.sigma = 0.05;
  params.lsigma = 0.075;
  const ScanMatcher m(params);
  // Endpoint 1 cm above the mean: d² = 1e-4, score = exp(-1e-4 / 0.05) = exp(-0.002),
  // log p = -1e-4 / 0.075.
  const ScoreAndLikelihood r = m.score_and_likelihood(map, {0, 0, 0}, points_of({{1.0, 0.01}}));
  EXPECT_NEAR(std::exp(-0.002), r.score, 1e-9);
  EXPECT_NEAR(-1e-4 / 0.075, r.log_likelihood, 1e-9);
  // 4 cm along x, in the next cell (21, 0) but within the 3x3 kernel:
  // d² = 16e-4, score = exp(-0.032).
  const ScoreAndLikelihood r2 = m.score_and_likelihood(map, {0, 0, 0}, points_of({{1.04, 0.0}}));
  EXPECT_NEAR(std::exp(-0.032), r2.score, 1e-7);
  EXPECT_NEAR(-16e-4 / 0.075, r2.log_likelihood, 1e-7);
  EXPECT_EQ(1, r2.matched_beams);
}

TEST(ScanMatcherTest, MeanInsideTheCellIsUsedNotTheCentre) {
  // Cell (20, 0) holds endpoints 1.01 and 1.02: mean x = 1.015. A beam ending at
  // 1.015 matches it exactly (score 1); one at the cell centre 1.0 is 1.5 cm off.
  GridMap map(kDelta);
  map.add_endpoint(1.01, 0.0);
  map.add_endpoint(1.02, 0.0);
  const ScanMatcher m(ScanMatcherOptions{});
  EXPECT_NEAR(1.0, m.score(map, {0, 0, 0}, points_of({{1.015, 0.0}})), 1e-9);
  EXPECT_NEAR(std::exp(-0.015 * 0.015 / 0.05), m.score(map, {0, 0, 0}, points_of({{1.0, 0.0}})),
              1e-7);
}

TEST(ScanMatcherTest, NearestOccupiedCellInTheKernelWins) {
  // Occupied cells (19, 0) and (21, 0); an endpoint at x = 1.01 is 6 cm from
  // the first mean (0.95) and 4 cm from the second (1.05): d² = 16e-4.
  GridMap map(kDelta);
  map.add_endpoint(0.95, 0.0);
  map.add_endpoint(1.05, 0.0);
  const ScanMatcher m(ScanMatcherOptions{});
  const ScoreAndLikelihood r = m.score_and_likelihood(map, {0, 0, 0}, points_of({{1.01, 0.0}}));
  EXPECT_NEAR(std::exp(-16e-4 / 0.05), r.score, 1e-7);
  EXPECT_NEAR(-16e-4 / 0.075, r.log_likelihood, 1e-7);
}

TEST(ScanMatcherTest, UnmatchedBeamHasTheNoMatchLikelihood) {
  GridMap map(kDelta);
  map.add_endpoint(1.0, 0.0);
  ScanMatcherOptions params;
  params.lsigma = 0.075;
  const ScanMatcher m(params);
  // (3, 3) has no occupied cell in its 3x3 kernel: it adds nothing to the score
  // and -0.5 / lsigma to log p. The matched beam adds 1 and 0.
  const ScoreAndLikelihood r =
      m.score_and_likelihood(map, {0, 0, 0}, points_of({{3.0, 3.0}, {1.0, 0.0}}));
  EXPECT_DOUBLE_EQ(1.0, r.score);
  EXPECT_DOUBLE_EQ(-0.5 / 0.075, r.log_likelihood);
  EXPECT_EQ(1, r.matched_beams);
  // An empty map: no beam matches.
  const GridMap empty(kDelta);
  const ScoreAndLikelihood e =
      m.score_and_likelihood(empty, {0, 0, 0}, points_of({{3.0, 3.0}, {1.0, 0.0}}));
  EXPECT_EQ(0.0, e.score);
  EXPECT_DOUBLE_EQ(2 * (-0.5 / 0.075), e.log_likelihood);
  EXPECT_EQ(0, e.matched_beams);
}

TEST(ScanMatcherTest, KernelSize) {
  GridMap map(kDelta);
  map.add_endpoint(1.0, 0.0);  // cell (20, 0)
  ScanMatcherOptions p0, p1;
  p0.kernel_size = 0;
  p1.kernel_size = 1;
  const ScanMatcher m0(p0), m1(p1);
  // Endpoint (1.05, 0.05): cell (21, 1), diagonal neighbour of the occupied cell.
  const ScanPoints diagonal = points_of({{1.05, 0.05}});
  // Kernel 0 looks only at cell (21, 1): no match.
  const ScoreAndLikelihood r0 = m0.score_and_likelihood(map, {0, 0, 0}, diagonal);
  EXPECT_EQ(0.0, r0.score);
  EXPECT_EQ(0, r0.matched_beams);
  EXPECT_DOUBLE_EQ(-0.5 / p0.lsigma, r0.log_likelihood);
  // Kernel 1 reaches (20, 0): d² = 0.05² + 0.05² = 0.005, score exp(-0.1).
  const ScoreAndLikelihood r1 = m1.score_and_likelihood(map, {0, 0, 0}, diagonal);
  EXPECT_NEAR(std::exp(-0.005 / 0.05), r1.score, 1e-7);
  EXPECT_EQ(1, r1.matched_beams);
  // Two cells away (1.10 -> cell 22): outside a kernel of 1, inside one of 2.
  const ScanPoints two_away = points_of({{1.10, 0.0}});
  EXPECT_EQ(0.0, m1.score(map, {0, 0, 0}, two_away));
  ScanMatcherOptions p2;
  p2.kernel_size = 2;
  EXPECT_NEAR(std::exp(-0.01 / 0.05), ScanMatcher(p2).score(map, {0, 0, 0}, two_away), 1e-7);
  // Kernel 0 still matches an endpoint inside the occupied cell itself.
  EXPECT_NEAR(std::exp(-0.0004 / 0.05), m0.score(map, {0, 0, 0}, points_of({{1.02, 0.0}})), 1e-7);
}

TEST(ScanMatcherTest, FreeCellCheckRejectsACellWithAHitInFront) {
  // A beam from the origin along +x ends at 1.0 (cell 20); its free-check point
  // is 1.0 - sqrt(2) 0.05 = 0.929 (cell 19), one cell back along the beam.
  const ScanPoints beam = make_scan_points(
      [] {
        LaserScan s;
        s.ranges_m = {1.0f};
        return s;
      }(),
      sensor_config(), sensor_config());
  ASSERT_EQ(1u, beam.matched.size());
  ASSERT_NEAR(1.0 - 0.05 * std::sqrt(2.0), beam.matched[0].fx, 1e-12);

  GridMap map(kDelta);
  map.add_endpoint(1.0, 0.0);   // the wall, cell (20, 0)
  map.add_endpoint(0.95, 0.0);  // a hit directly in front of it, cell (19, 0)

  ScanMatcherOptions off, on, on_k0;
  on.free_cell_check = true;
  on_k0.free_cell_check = true;
  on_k0.kernel_size = 0;
  // Without the check the beam lands on the wall's mean: score 1.
  EXPECT_DOUBLE_EQ(1.0, ScanMatcher(off).score(map, {0, 0, 0}, beam));
  // With it, cell (20, 0) is rejected (cell (19, 0) in front is occupied);
  // kernel 0 then has nothing left.
  EXPECT_EQ(0.0, ScanMatcher(on_k0).score(map, {0, 0, 0}, beam));
  // With kernel 1, cell (19, 0) qualifies (cell (18, 0) in front of it is
  // free): d = 5 cm, score exp(-0.0025 / 0.05).
  EXPECT_NEAR(std::exp(-0.05), ScanMatcher(on).score(map, {0, 0, 0}, beam), 1e-7);

  // Without the hit in front, the check accepts the wall cell.
  GridMap clean(kDelta);
  clean.add_endpoint(1.0, 0.0);
  EXPECT_DOUBLE_EQ(1.0, ScanMatcher(on).score(clean, {0, 0, 0}, beam));
  EXPECT_DOUBLE_EQ(1.0, ScanMatcher(on_k0).score(clean, {0, 0, 0}, beam));
}

TEST(ScanMatcherTest, RobotPoseAndLaserOffsetAreApplied) {
  GridMap map(kDelta);
  map.add_endpoint(1.0, 2.0);
  const ScanMatcher m(ScanMatcherOptions{});
  // Robot at (1, 1) facing +y: a beam 1 m straight ahead ends on (1, 2).
  EXPECT_NEAR(1.0, m.score(map, {1.0, 1.0, kPi / 2}, points_of({{1.0, 0.0}})), 1e-12);
  // Laser mounted 0.4 m ahead of the robot: a 0.6 m beam ends there too.
  EXPECT_NEAR(1.0, m.score(map, {1.0, 1.0, kPi / 2}, points_of({{0.6, 0.0}}, {0.4, 0.0, 0.0})),
              1e-12);
  // A laser turned by -pi/2 on a robot facing +y looks along world +x: the
  // same 1 m beam ends at (2, 1), 20 cells from the hit at (1, 2): no match.
  EXPECT_EQ(0.0, m.score(map, {1.0, 1.0, kPi / 2}, points_of({{1.0, 0.0}}, {0, 0, -kPi / 2})));
}

// ---------------------------------------------------------------------------
// Matching against two walls.

// Two walls drawn as one endpoint per cell centre: x = 2.0 for y in [-1, 1.5]
// (constrains x and θ) and y = 1.5 for x in [-1, 2] (constrains y).
GridMap two_wall_map() {
  GridMap map(kDelta);
  for (int iy = -20; iy <= 30; ++iy) map.add_endpoint(2.0, iy * kDelta);
  for (int ix = -20; ix < 40; ++ix) map.add_endpoint(ix * kDelta, 1.5);
  return map;
}

// The range from `laser` along world angle `a` to the two walls (inf if neither).
double cast(const Pose2& laser, double a) {
  const double c = std::cos(a), s = std::sin(a);
  double best = std::numeric_limits<double>::infinity();
  if (c > 1e-9) {
    const double t = (2.0 - laser.x) / c, y = laser.y + t * s;
    if (y >= -1.0 && y <= 1.5) best = std::min(best, t);
  }
  if (s > 1e-9) {
    const double t = (1.5 - laser.y) / s, x = laser.x + t * c;
    if (x >= -1.0 && x <= 2.0) best = std::min(best, t);
  }
  return best;
}

// A scan taken from `robot` (laser 0.1 m ahead of it) by exact ray casting,
// beams every 0.01 rad over [-0.6, 2.1) in the laser frame.
ScanPoints scan_from(const Pose2& robot) {
  LaserScan s;
  s.laser_offset = {0.1, 0.0, 0.0};
  s.start_angle_rad = -0.6;
  s.angle_increment_rad = 0.01;
  const Pose2 laser = compose(robot, s.laser_offset);
  for (int i = 0; i < 270; ++i)
    s.ranges_m.push_back(static_cast<float>(cast(laser, laser.theta + s.start_angle_rad +
                                                            i * s.angle_increment_rad)));
  const SlamConfig config = sensor_config();
  return make_scan_points(s, config, config);
}

const Pose2 kTruePose{0.3, 0.2, 0.1};

TEST(ScanMatcherTest, TwoWallScanSeesBothWalls) {
  const ScanPoints scan = scan_from(kTruePose);
  EXPECT_EQ(270u, scan.matched.size());  // every beam of this fan hits a wall
  EXPECT_EQ(0u, scan.no_return);
}

TEST(ScanMatcherTest, ScoreIsMaximalNearTheTruePose) {
  const GridMap map = two_wall_map();
  const ScanPoints scan = scan_from(kTruePose);
  const ScanMatcher m(ScanMatcherOptions{});
  const double at_truth = m.score(map, kTruePose, scan);
  // Every beam ends on a wall; its distance to the nearest cell mean is at most
  // half a cell along the wall, so each beam scores at least exp(-0.025²/0.05).
  EXPECT_GT(at_truth, 270 * std::exp(-0.025 * 0.025 / 0.05));
  EXPECT_LE(at_truth, 270.0);
  const Pose2 offsets[] = {{0.02, 0, 0},  {-0.02, 0, 0}, {0, 0.02, 0},
                           {0, -0.02, 0}, {0, 0, 0.0175}, {0, 0, -0.0175},
                           {0.05, -0.04, 0.035}};
  for (const Pose2& d : offsets) {
    const Pose2 off{kTruePose.x + d.x, kTruePose.y + d.y, kTruePose.theta + d.theta};
    EXPECT_LT(m.score(map, off, scan), at_truth)
        << "offset " << d.x << ", " << d.y << ", " << d.theta;
  }
}

void expect_recovers(const Pose2& start) {
  const GridMap map = two_wall_map();
  const ScanPoints scan = scan_from(kTruePose);
  const ScanMatcher m(ScanMatcherOptions{});
  const MatchResult r = m.match(map, start, scan);
  // Acceptance criterion: within 1 cm and 0.5 degree of the truth.
  EXPECT_NEAR(kTruePose.x, r.pose.x, 0.01);
  EXPECT_NEAR(kTruePose.y, r.pose.y, 0.01);
  EXPECT_NEAR(kTruePose.theta, r.pose.theta, 0.5 * kPi / 180);
  // The result reports its own score, which beats the start.
  EXPECT_DOUBLE_EQ(m.score(map, r.pose, scan), r.score);
  EXPECT_GT(r.score, m.score(map, start, scan));
  // One evaluation of the start, then per round six neighbours, or five after
  // a move (the way back is not scored again); at least iterations + 1 rounds.
  EXPECT_GE(r.evaluations, 1 + 5 * (ScanMatcherOptions{}.iterations + 1));
  EXPECT_LE(r.evaluations, 1 + 6 * 200);
}

TEST(ScanMatcherTest, MatchRecoversThePoseFromAPerturbedStart) {
  expect_recovers({kTruePose.x + 0.05, kTruePose.y - 0.04, kTruePose.theta + 2 * kPi / 180});
}

TEST(ScanMatcherTest, MatchRecoversThePoseFromOtherPerturbations) {
  expect_recovers({kTruePose.x - 0.05, kTruePose.y + 0.04, kTruePose.theta - 2 * kPi / 180});
  expect_recovers({kTruePose.x + 0.03, kTruePose.y + 0.05, kTruePose.theta - 1 * kPi / 180});
  expect_recovers({kTruePose.x - 0.04, kTruePose.y - 0.03, kTruePose.theta + 1.5 * kPi / 180});
}

TEST(ScanMatcherTest, MatchStaysAtTheTruePose) {
  const GridMap map = two_wall_map();
  const ScanPoints scan = scan_from(kTruePose);
  const MatchResult r = ScanMatcher(ScanMatcherOptions{}).match(map, kTruePose, scan);
  EXPECT_NEAR(kTruePose.x, r.pose.x, 0.01);
  EXPECT_NEAR(kTruePose.y, r.pose.y, 0.01);
  EXPECT_NEAR(kTruePose.theta, r.pose.theta, 0.5 * kPi / 180);
}

// Precision does not depend on where the robot is: the same walls and scan
// 1e7 m from the origin in x and y (the odometry limit of laser_scan.h, a
// whole number of cells away, 2e8 of them) score as at the origin, to 1e-9
// per beam, and the climb ends at the same pose relative to the walls. (A
// single-precision search must compute in a local frame to pass: floats are
// 1 m apart at 1e7 m.)
TEST(ScanMatcherTest, FarFromTheOriginScoresAndMatchesAsAtTheOrigin) {
  constexpr double kFar = 1e7;  // 2e8 cells of 0.05 m
  GridMap near_map = two_wall_map(), far_map(kDelta);
  for (int iy = -20; iy <= 30; ++iy) far_map.add_endpoint(kFar + 2.0, -kFar + iy * kDelta);
  for (int ix = -20; ix < 40; ++ix) far_map.add_endpoint(kFar + ix * kDelta, -kFar + 1.5);
  const ScanPoints scan = scan_from(kTruePose);
  const ScanMatcher m(ScanMatcherOptions{});
  const auto far = [&](const Pose2& p) { return Pose2{kFar + p.x, -kFar + p.y, p.theta}; };
  const Pose2 poses[] = {kTruePose, {0.35, 0.16, 0.135}, {0.25, 0.23, 0.07}};
  for (const Pose2& p : poses) {
    const double at_origin = m.score(near_map, p, scan);
    EXPECT_GT(at_origin, 10.0);
    EXPECT_NEAR(at_origin, m.score(far_map, far(p), scan), 1e-9 * 270) << p.x << ", " << p.y;
    EXPECT_NEAR(m.score_and_likelihood(near_map, p, scan).log_likelihood,
                m.score_and_likelihood(far_map, far(p), scan).log_likelihood, 1e-9 * 270);
  }
  const Pose2 start{kTruePose.x + 0.05, kTruePose.y - 0.04, kTruePose.theta + 2 * kPi / 180};
  const MatchResult a = m.match(near_map, start, scan), b = m.match(far_map, far(start), scan);
  EXPECT_NEAR(a.pose.x, b.pose.x - kFar, 1e-6);
  EXPECT_NEAR(a.pose.y, b.pose.y + kFar, 1e-6);
  EXPECT_NEAR(a.pose.theta, b.pose.theta, 1e-9);
  EXPECT_NEAR(kTruePose.x, b.pose.x - kFar, 0.01);
  EXPECT_NEAR(kTruePose.y, b.pose.y + kFar, 0.01);
}

// The climb as scan_matcher.h states it, every neighbour scored in full with
// score(): match() stops scoring a neighbour once it cannot win, and must end
// where this ends, with the same score and the same number of poses scored.
MatchResult reference_climb(const ScanMatcherOptions& p, const GridMap& map, const Pose2& initial,
                            const ScanPoints& scan) {
  const ScanMatcher m(p);
  MatchResult r;
  Pose2 current = initial;
  double current_score = m.score(map, current, scan);
  r.evaluations = 1;
  double best_score = -1.0, lstep = p.lstep_m, astep = p.astep_rad;
  int refinements = 0, came_by = -1;
  do {
    if (best_score >= current_score) {
      ++refinements;
      lstep *= 0.5;
      astep *= 0.5;
      came_by = -1;
    }
    best_score = current_score;
    Pose2 best = current;
    int best_move = -1;
    const Pose2 moves[6] = {{lstep, 0, 0}, {-lstep, 0, 0}, {0, -lstep, 0},
                            {0, lstep, 0}, {0, 0, astep},  {0, 0, -astep}};
    for (int i = 0; i < 6; ++i) {
      if (came_by >= 0 && i == (came_by ^ 1)) continue;
      const Pose2 c{current.x + moves[i].x, current.y + moves[i].y, current.theta + moves[i].theta};
      const double sc = m.score(map, c, scan);
      ++r.evaluations;
      if (sc > current_score) {
        current_score = sc;
        best = c;
        best_move = i;
      }
    }
    current = best;
    came_by = best_move;
  } while (current_score > best_score || refinements < p.iterations);
  r.pose = {current.x, current.y, normalize_angle(current.theta)};
  r.score = best_score;
  return r;
}

// On walls whose cell means scatter within their cells, a scan with beams
// that match nothing, and 125 starts up to 0.15 m and 0.1 rad off: every climb
// equals the reference bit for bit.
TEST(ScanMatcherTest, MatchEqualsTheClimbThatScoresEveryNeighbourInFull) {
  GridMap map(kDelta);
  uint32_t state = 12345;
  const auto jitter = [&state] {  // in [-0.02, 0.02] m
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / (1u << 24) - 0.5) * 0.04;
  };
  for (int iy = -20; iy <= 30; ++iy) map.add_endpoint(2.0 + jitter(), iy * kDelta + jitter());
  for (int ix = -20; ix < 40; ++ix) map.add_endpoint(ix * kDelta + jitter(), 1.5 + jitter());
  ScanPoints scan = scan_from(kTruePose);
  for (int i = 0; i < 40; ++i) scan.matched.push_back({-3.0, -3.0 + 0.1 * i, 0.0, 0.0});  // nothing there
  for (const ScanMatcherOptions& p : {ScanMatcherOptions{}, [] {
         ScanMatcherOptions q;
         q.kernel_size = 2;
         q.iterations = 3;
         return q;
       }()}) {
    const ScanMatcher m(p);
    int moved = 0;
    for (int a = -2; a <= 2; ++a)
      for (int b = -2; b <= 2; ++b)
        for (int c = -2; c <= 2; ++c) {
          const Pose2 start{kTruePose.x + 0.075 * a, kTruePose.y + 0.06 * b,
                            kTruePose.theta + 0.05 * c};
          const MatchResult want = reference_climb(p, map, start, scan);
          const MatchResult got = m.match(map, start, scan);
          EXPECT_EQ(want.pose.x, got.pose.x) << a << " " << b << " " << c;
          EXPECT_EQ(want.pose.y, got.pose.y) << a << " " << b << " " << c;
          EXPECT_EQ(want.pose.theta, got.pose.theta) << a << " " << b << " " << c;
          EXPECT_EQ(want.score, got.score) << a << " " << b << " " << c;
          EXPECT_EQ(want.evaluations, got.evaluations) << a << " " << b << " " << c;
          moved += want.pose.x != start.x || want.pose.y != start.y;
        }
    EXPECT_GT(moved, 100);  // the climbs went somewhere
  }
}

TEST(ScanMatcherTest, MatchBestOfKeepsTheClimbWithTheHighestScore) {
  const GridMap map = two_wall_map();
  const ScanPoints scan = scan_from(kTruePose);
  const ScanMatcher m(ScanMatcherOptions{});
  // 0.8 rad and 0.6 m off: most beams land metres from their wall, far outside
  // the 3 x 3 window, and the climber stops at a wrong optimum.
  const Pose2 far{kTruePose.x - 0.6, kTruePose.y - 0.2, kTruePose.theta + 0.8};
  const Pose2 near{kTruePose.x + 0.03, kTruePose.y + 0.02, kTruePose.theta - 0.01};
  const MatchResult from_far = m.match(map, far, scan);
  const MatchResult from_near = m.match(map, near, scan);
  ASSERT_GT(std::hypot(from_far.pose.x - kTruePose.x, from_far.pose.y - kTruePose.y) +
                std::fabs(from_far.pose.theta - kTruePose.theta),
            0.05);
  ASSERT_LT(from_far.score, from_near.score);
  for (const MatchResult& r : {m.match_best_of(map, {far, near}, scan),
                               m.match_best_of(map, {near, far}, scan)}) {
    EXPECT_EQ(from_near.pose.x, r.pose.x);
    EXPECT_EQ(from_near.pose.y, r.pose.y);
    EXPECT_EQ(from_near.pose.theta, r.pose.theta);
    EXPECT_EQ(from_near.score, r.score);
    EXPECT_EQ(from_far.evaluations + from_near.evaluations, r.evaluations);
  }
  EXPECT_NEAR(kTruePose.x, from_near.pose.x, 0.01);
  EXPECT_NEAR(kTruePose.y, from_near.pose.y, 0.01);
  EXPECT_NEAR(kTruePose.theta, from_near.pose.theta, 0.5 * kPi / 180);
  // One start is match() itself; equal scores keep the earlier start.
  const MatchResult one = m.match_best_of(map, {far}, scan);
  EXPECT_EQ(from_far.pose.x, one.pose.x);
  EXPECT_EQ(from_far.evaluations, one.evaluations);
  const MatchResult twice = m.match_best_of(map, {far, far}, scan);
  EXPECT_EQ(from_far.pose.theta, twice.pose.theta);
  EXPECT_EQ(2 * from_far.evaluations, twice.evaluations);
}

TEST(ScanMatcherTest, MatchOnAnEmptyMapKeepsTheStart) {
  // No beam can match: every score is 0, nothing improves, the climber gives
  // up after its refinements and returns the start with score 0.
  const GridMap empty(kDelta);
  const Pose2 start{1.0, -2.0, 0.5};
  ScanMatcherOptions p;
  p.iterations = 3;
  const MatchResult r = ScanMatcher(p).match(empty, start, scan_from(kTruePose));
  EXPECT_EQ(start.x, r.pose.x);
  EXPECT_EQ(start.y, r.pose.y);
  EXPECT_EQ(start.theta, r.pose.theta);
  EXPECT_EQ(0.0, r.score);
  // The start, then one round of six per step size: the first and 3 refinements.
  EXPECT_EQ(1 + 6 * 4, r.evaluations);
}

}  // namespace
}  // namespace rbpf
