// ScanTracker on hand-built worlds whose map holds exactly their walls (each
// sampled every 5 cm into a 5 cm grid) and whose scans are ray cast from known
// poses (a 180-degree laser, one beam per degree, 30 m). The "filter" is
// perfect: each scan is tracked from the true pose of the one before, so
// whatever the tracker adds to the odometry must be the laser's correction.
#include "core/odometry/scan_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/slam_config.h"

namespace rbpf {
namespace {

constexpr double kDeg = kPi / 180.0;

void expect_same(const Pose2& a, const Pose2& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
}

struct Segment {
  double x0, y0, x1, y1;
};

struct World {
  std::vector<Segment> walls;
  GridMap map{0.05};

  explicit World(std::vector<Segment> w) : walls(std::move(w)) {
    for (const Segment& s : walls) {
      const int n = static_cast<int>(std::hypot(s.x1 - s.x0, s.y1 - s.y0) / 0.05);
      for (int i = 0; i <= n; ++i) {
        const double f = static_cast<double>(i) / n;
        map.add_endpoint(s.x0 + f * (s.x1 - s.x0), s.y0 + f * (s.y1 - s.y0));
      }
    }
  }

  // Distance along the ray from (x, y) at angle a to the nearest wall; 50 m
  // (the sensor's "no return") beyond 30 m.
  double range(double x, double y, double a) const {
    const double dx = std::cos(a), dy = std::sin(a);
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : walls) {
      const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
      const double den = dx * ey - dy * ex;
      if (std::fabs(den) < 1e-12) continue;
      const double t = ((s.x0 - x) * ey - (s.y0 - y) * ex) / den;  // along the ray
      const double u = ((s.x0 - x) * dy - (s.y0 - y) * dx) / den;  // along the wall
      if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
    return best <= 30.0 ? best : 50.0;
  }

  // The scan seen from `truth`, carrying `odometry`.
  LaserScan scan(const Pose2& truth, const Pose2& odometry, double time_s) const {
    LaserScan s;
    s.timestamp_s = time_s;
    s.odometry = odometry;
    s.start_angle_rad = -kPi / 2;
    s.angle_increment_rad = kDeg;
    for (int i = 0; i <= 180; ++i)
      s.ranges_m.push_back(static_cast<float>(range(truth.x, truth.y, truth.theta + s.start_angle_rad + i * kDeg)));
    return s;
  }
};

// An irregular room, 12 m x 9 m, with a pillar and a recess: no symmetry.
World room() {
  return World({{0, 0, 12, 0}, {12, 0, 12, 5}, {12, 5, 10, 5}, {10, 5, 10, 9}, {10, 9, 0, 9}, {0, 9, 0, 6},
                {0, 6, -1.5, 6}, {-1.5, 6, -1.5, 3}, {-1.5, 3, 0, 3}, {0, 3, 0, 0}, {4, 3, 5, 3}, {5, 3, 5, 4},
                {5, 4, 4, 4}, {4, 4, 4, 3}});
}

// Feeds `truths` with odometry `odometry[k]`, each tracked from the true
// previous pose; returns the tracker's outputs.
std::vector<Pose2> track_all(ScanTracker& tracker, const World& world, const std::vector<Pose2>& truths,
                             const std::vector<Pose2>& odometry) {
  std::vector<Pose2> out;
  for (size_t k = 0; k < truths.size(); ++k)
    out.push_back(tracker.track(world.scan(truths[k], odometry[k], 0.1 * static_cast<double>(k)), &world.map,
                                k > 0 ? truths[k - 1] : truths[0]));
  return out;
}

// Eight scans driving along +x with exact odometry (they set the typical
// score), then a turn of 60 degrees that the wheels report as 60 - lost_deg,
// with `slip_m` of sideways slip unreported, then `after` scans driving on
// 0.1 m each with exact increments. Returns the tracker's poses from the turn on,
// each against the truth (x_true⁻¹ ⊕ x_tracked, in the world frame of the
// tracker's start, which is the truth's).
std::vector<Pose2> errors_after_a_lossy_turn(ScanTracker& tracker, double lost_deg, double slip_m, int after) {
  const World world = room();
  std::vector<Pose2> truths, odometry;
  for (int k = 0; k < 8; ++k) truths.push_back({5.5 + 0.05 * k, 6.0, 0.0});
  odometry = truths;
  const Pose2 turned{truths.back().x, truths.back().y + slip_m, 60.0 * kDeg};
  const Pose2 reported{turned.x, turned.y - slip_m, (60.0 - lost_deg) * kDeg};
  for (int k = 0; k <= after; ++k) {
    truths.push_back(compose(turned, {0.1 * k, 0.0, 0.0}));
    odometry.push_back(compose(reported, {0.1 * k, 0.0, 0.0}));
  }
  // Tracked from the tracker's own previous pose, as the filter would give it.
  std::vector<Pose2> errors;
  Pose2 previous = truths[0];
  for (size_t k = 0; k < truths.size(); ++k) {
    const Pose2 out = tracker.track(world.scan(truths[k], odometry[k], 0.1 * static_cast<double>(k)), &world.map, previous);
    // The output is odometry in the tracker's frame, which is the truth's
    // here: the first scan's odometry is its true pose.
    previous = out;
    if (k >= 8) errors.push_back(between(truths[k], out));
  }
  return errors;
}

TEST(ScanTrackerTest, RecoversATwentyFiveDegreeRotationErrorInAHandBuiltRoom) {
  SlamConfig config;
  config.tracker_corrects_odometry = true;
  ScanTracker tracker(config, config);
  const std::vector<Pose2> e = errors_after_a_lossy_turn(tracker, 25.0, 0.0, 5);
  // The turn's scan takes most of the loss back at once (the odometry's
  // noise at a 35-degree turn leaves it some say), the scans driving on the rest.
  EXPECT_LT(std::fabs(e[0].theta), 0.25 * 25.0 * kDeg);
  EXPECT_LT(std::fabs(e.back().theta), 0.5 * kDeg);
  EXPECT_LT(std::hypot(e.back().x, e.back().y), 0.02);
  EXPECT_GE(tracker.stats().disagreements, 1u);
  EXPECT_FALSE(tracker.stats().laser_only);
  // Without the tracker the odometry's 25 degrees stay lost: the test can fail.
  const Pose2 untracked{5.85, 6.0, 35.0 * kDeg};
  EXPECT_GT(std::fabs(between({5.85, 6.0, 60.0 * kDeg}, untracked).theta), 20.0 * kDeg);
}

// 50 degrees and 0.3 m lost: beyond the climb's reach, within the guard's window.
TEST(ScanTrackerTest, ALossBeyondTheClimbsReachIsFoundByTheGuardsSearch) {
  SlamConfig config;
  config.tracker_corrects_odometry = true;
  ScanTracker tracker(config, config);
  const std::vector<Pose2> e = errors_after_a_lossy_turn(tracker, 50.0, 0.3, 5);
  EXPECT_LT(std::fabs(e.back().theta), 0.5 * kDeg);
  EXPECT_LT(std::hypot(e.back().x, e.back().y), 0.02);
  EXPECT_GE(tracker.stats().searches_taken, 1u);
  EXPECT_GE(tracker.stats().odometry_faults, 1u);
  // Without the guard the climb stops short.
  config.tracking_guard = false;
  ScanTracker climb_only(config, config);
  EXPECT_GT(std::fabs(errors_after_a_lossy_turn(climb_only, 50.0, 0.3, 5).back().theta), 5.0 * kDeg);
}

// A corridor 2 m wide and 200 m long (within 30 m no beam sees an end); the
// robot drives 0.3 m per scan along its axis, the odometry says 0.4 m and a
// drift of `drift_m` per scan towards a wall. Returns the tracker's steps.
std::vector<Pose2> corridor_steps(ScanTracker& tracker, double drift_m) {
  const World world({{-100, -1, 100, -1}, {-100, 1, 100, 1}});
  std::vector<Pose2> truths, odometry;
  for (int k = 0; k < 5; ++k) {
    truths.push_back({0.3 * k, 0.0, 0.0});
    odometry.push_back({0.4 * k, drift_m * k, 0.0});
  }
  const std::vector<Pose2> out = track_all(tracker, world, truths, odometry);
  std::vector<Pose2> steps;
  for (size_t k = 1; k < out.size(); ++k) steps.push_back(between(out[k - 1], out[k]));
  return steps;
}

TEST(ScanTrackerTest, KeepsTheOdometryAlongAFeaturelessCorridor) {
  SlamConfig config;
  config.tracker_corrects_odometry = true;
  ScanTracker tracker(config, config);
  // Along the corridor the laser knows nothing: the odometry's 0.4 m stay,
  // though the truth is 0.3. Across it the laser pulls towards the axis.
  for (const Pose2& step : corridor_steps(tracker, 0.04)) {
    EXPECT_NEAR(0.4, step.x, 0.005) << "along the corridor: the odometry's";
    EXPECT_LT(step.y, 0.04) << "across: pulled towards the axis";
  }
}

TEST(ScanTrackerTest, WithoutOdometryTracksAtConstantVelocity) {
  const World world = room();
  SlamConfig config;
  ScanTracker tracker(config, config);
  // The odometry never moves; the robot drives an arc, 0.08 m and 2 degrees per scan.
  std::vector<Pose2> truths;
  Pose2 x{3.0, 6.0, 0.0};
  for (int k = 0; k < 20; ++k) {
    truths.push_back(x);
    x = compose(x, {0.08, 0.0, 2.0 * kDeg});
  }
  const std::vector<Pose2> odometry(truths.size(), Pose2{1.0, 2.0, 0.5});
  const std::vector<Pose2> out = track_all(tracker, world, truths, odometry);
  EXPECT_TRUE(tracker.stats().laser_only);
  for (size_t k = 1; k < out.size(); ++k) {
    const Pose2 step = between(out[k - 1], out[k]), truth = between(truths[k - 1], truths[k]);
    EXPECT_NEAR(truth.x, step.x, 0.01) << k;
    EXPECT_NEAR(truth.y, step.y, 0.01) << k;
    EXPECT_NEAR(truth.theta, step.theta, 0.5 * kDeg) << k;
  }
}

TEST(ScanTrackerTest, PassesOnTheFirstScanAJumpAndScansWithoutAMap) {
  const World world = room();
  SlamConfig config;
  config.tracker_corrects_odometry = true;
  config.max_odometry_jump_m = 1.0;
  ScanTracker tracker(config, config);
  const Pose2 a{3.0, 6.0, 0.0}, b{3.1, 6.0, 0.0};
  expect_same(a, tracker.track(world.scan(a, a, 0.0), &world.map, a));
  // 5 m in one scan: a discontinuity, handed on as it came.
  const Pose2 far{8.1, 6.0, 0.0};
  expect_same(far, tracker.track(world.scan(b, far, 0.1), &world.map, a));
  // No map: the odometry's step, untouched.
  const Pose2 next = tracker.track(world.scan(b, {8.2, 6.0, 0.0}, 0.2), nullptr, b);
  EXPECT_NEAR(8.2, next.x, 1e-12);
  EXPECT_EQ(3u, tracker.stats().passed_on);
  EXPECT_EQ(0u, tracker.stats().scans);
}

TEST(ScanTrackerTest, AScanTheFilterRejectsLeavesTheTrackerAsItWas) {
  const World world = room();
  SlamConfig config;
  config.tracker_corrects_odometry = true;
  ScanTracker tracker(config, config);
  const Pose2 a{3.0, 6.0, 0.0};
  tracker.track(world.scan(a, a, 0.0), &world.map, a);
  LaserScan bad = world.scan(a, {std::nan(""), 6.0, 0.0}, 0.1);
  const Pose2 back = tracker.track(bad, &world.map, a);
  EXPECT_TRUE(std::isnan(back.x));
  EXPECT_EQ(0u, tracker.stats().scans);
  const Pose2 b{3.1, 6.0, 0.0};
  const Pose2 out = tracker.track(world.scan(b, b, 0.2), &world.map, a);
  EXPECT_NEAR(b.x, out.x, 0.01);
  EXPECT_EQ(1u, tracker.stats().scans);
}

// The default: moving wheel odometry is left to the filter, bit for bit (a
// 25-degree loss goes through), and nothing is matched; a log's first still
// scans are tracked as laser-only until the odometry moves.
TEST(ScanTrackerTest, ByDefaultMovingOdometryPassesThroughUntouched) {
  const World world = room();
  SlamConfig config;
  ASSERT_FALSE(config.tracker_corrects_odometry);
  ScanTracker tracker(config, config);
  const Pose2 a{5.5, 6.0, 0.0};
  expect_same(a, tracker.track(world.scan(a, a, 0.0), &world.map, a));
  Pose2 previous = a;
  for (int k = 1; k <= 8; ++k) {
    const Pose2 truth{5.5 + 0.05 * k, 6.0, 0.0};
    const Pose2 odometry{truth.x, truth.y, k == 8 ? -25.0 * kDeg : 0.0};
    const Pose2 out = tracker.track(world.scan(truth, odometry, 0.1 * k), &world.map, previous);
    EXPECT_EQ(odometry.x, out.x);
    EXPECT_EQ(odometry.y, out.y);
    EXPECT_EQ(odometry.theta, out.theta);
    previous = out;
  }
  EXPECT_EQ(0u, tracker.stats().scans);
  EXPECT_EQ(8u, tracker.stats().wheel_odometry);
  EXPECT_FALSE(tracker.stats().laser_only);
}

// fuse() on numbers worked out by hand: Σ = diag(σ²), I diagonal, so each
// axis is x̂ + I / (1/σ² + I) d.
TEST(ScanTrackerTest, FuseWeighsEachAxisByWhatEachSideKnows) {
  const Pose2 predicted{1.0, 2.0, 0.5}, matched{1.02, 1.96, 0.51};  // d = (0.02, -0.04, 0.01)
  const Eigen::Matrix3d prior = Eigen::Vector3d(0.01 * 0.01, 0.02 * 0.02, 0.01 * 0.01).asDiagonal();
  // x: the laser knows as much as the odometry (1e4 each): half the way.
  // y: the laser knows nothing (a corridor along y): the odometry's.
  // θ: the laser knows 99 times more: 99% of the way.
  const Eigen::Matrix3d information = Eigen::Vector3d(1e4, 0.0, 99e4).asDiagonal();
  bool gated = true;
  const Pose2 x = ScanTracker::fuse(predicted, prior, matched, information, &gated);
  EXPECT_FALSE(gated);
  EXPECT_NEAR(1.01, x.x, 1e-12);
  EXPECT_NEAR(2.0, x.y, 1e-12);
  EXPECT_NEAR(0.5099, x.theta, 1e-12);
}

TEST(ScanTrackerTest, FuseTakesTheLaserWhereTheOdometryDisagreesBeyondItsNoise) {
  const Pose2 predicted{1.0, 2.0, 0.5}, matched{1.0, 2.0, 0.9};  // 0.4 rad: 40 σ of the odometry
  const Eigen::Matrix3d prior = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  const Eigen::Matrix3d information = Eigen::Vector3d(1e4, 1e4, 1e6).asDiagonal();
  bool gated = false;
  const Pose2 x = ScanTracker::fuse(predicted, prior, matched, information, &gated);
  EXPECT_TRUE(gated);
  // Against the uninformative prior (1 rad²) the laser's 1e6 decides: 1 - 1e-6 of the way.
  EXPECT_NEAR(0.9, x.theta, 1e-6);
  EXPECT_NEAR(1.0, x.x, 1e-12);
}

}  // namespace
}  // namespace rbpf
