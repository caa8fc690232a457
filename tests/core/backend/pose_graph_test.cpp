// PoseGraph: tiny hand-built graphs whose optima are known exactly, so each
// check compares with a number worked out here rather than a tolerance on
// "looks right".
#include "core/backend/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace rbpf {
namespace {

PoseGraphEdge make_edge(int from, int to, const Pose2& measurement, double information = 1.0,
                        bool robust = false) {
  PoseGraphEdge e;
  e.from = from;
  e.to = to;
  e.measurement = measurement;
  e.information = information * Eigen::Matrix3d::Identity();
  e.robust = robust;
  return e;
}

void expect_pose_near(const Pose2& expected, const Pose2& actual, double tol_m, double tol_rad) {
  EXPECT_NEAR(expected.x, actual.x, tol_m);
  EXPECT_NEAR(expected.y, actual.y, tol_m);
  EXPECT_NEAR(0.0, normalize_angle(actual.theta - expected.theta), tol_rad);
  EXPECT_GT(actual.theta, -kPi);
  EXPECT_LE(actual.theta, kPi);
}

// The 10 m x 10 m square driven counter-clockwise in 5 m steps from the
// origin, heading +x, turning left by pi/2 at each corner: 8 nodes, the
// headings 0, 0, pi/2, pi/2, pi, pi, -pi/2, -pi/2 (so the loop passes
// through theta = pi). Every step, the closure 7 -> 0 included, is (5, 0, 0)
// or (5, 0, pi/2) seen from the node before.
std::vector<Pose2> true_square() {
  const double h = kPi / 2.0;
  return {{0, 0, 0},  {5, 0, 0},  {10, 0, h}, {10, 5, h},
          {10, 10, kPi}, {5, 10, kPi}, {0, 10, -h}, {0, 5, -h}};
}

// Nodes at `initial`, odometry edges i -> i+1 and the closure last -> 0
// (edge n - 1), all measuring the relative poses of `truth`.
PoseGraph loop_graph(const std::vector<Pose2>& truth, const std::vector<Pose2>& initial,
                     double odometry_information, double closure_information,
                     bool robust_closure = true) {
  PoseGraph g;
  for (const Pose2& p : initial) g.add_node(p);
  const int n = static_cast<int>(truth.size());
  for (int i = 0; i + 1 < n; ++i)
    g.add_edge(make_edge(i, i + 1, between(truth[i], truth[i + 1]), odometry_information));
  g.add_edge(make_edge(n - 1, 0, between(truth[n - 1], truth[0]), closure_information, robust_closure));
  return g;
}

// Dead reckoning from truth[0] with the true steps, each turning `bias` rad
// too far: the loop does not close.
std::vector<Pose2> biased_odometry(const std::vector<Pose2>& truth, double bias) {
  std::vector<Pose2> out{truth[0]};
  for (size_t i = 1; i < truth.size(); ++i) {
    Pose2 step = between(truth[i - 1], truth[i]);
    step.theta += bias;
    out.push_back(compose(out.back(), step));
  }
  return out;
}

// Three steps along x, theta 0, x0 = 0 fixed, each step's measurement
// `step`, plus closures 0 -> 3. All errors stay along x (y = theta = 0 is
// consistent with every edge), so the problem is linear least squares in
// x1, x2, x3.
PoseGraph line_graph(double step) {
  PoseGraph g;
  for (int i = 0; i < 4; ++i) g.add_node({step * i, 0.0, 0.0});
  for (int i = 0; i < 3; ++i) g.add_edge(make_edge(i, i + 1, {step, 0.0, 0.0}));
  return g;
}

TEST(PoseGraphTest, ConsistentChainStaysWhereItIs) {
  // Poses composed from the very measurements the edges hold: every error is
  // zero up to rounding, so the first Gauss–Newton step is negligible and no
  // pose moves (not even by rounding: a negligible step is not applied).
  const Pose2 step{1.0, 0.2, 0.3};
  PoseGraph g;
  g.add_node({2.0, -1.0, 0.5});
  for (int i = 1; i < 6; ++i) {
    g.add_node(compose(g.poses().back(), step));
    g.add_edge(make_edge(i - 1, i, step));
  }
  const std::vector<Pose2> before = g.poses();
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 1);
  EXPECT_LT(r.initial_chi2, 1e-20);
  EXPECT_EQ(r.initial_chi2, r.final_chi2);
  for (size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(before[i].x, g.poses()[i].x);
    EXPECT_EQ(before[i].y, g.poses()[i].y);
    EXPECT_EQ(before[i].theta, g.poses()[i].theta);
  }

  // Exactly representable along x: chi2 is exactly 0, nothing to do.
  PoseGraph line = line_graph(1.0);
  const PoseGraphResult lr = line.optimise();
  EXPECT_TRUE(lr.converged);
  EXPECT_EQ(0, lr.iterations);
  EXPECT_EQ(0.0, lr.initial_chi2);
}

TEST(PoseGraphTest, SquareLoopClosesOntoTheTrueSquare) {
  // Every edge agrees with the true square, so its optimum is the true
  // square exactly (chi2 0), node 0 fixed at the origin. The initial guess
  // is dead reckoning that over-turns 0.05 rad a step: 0.35 rad by node 7,
  // which is 1.9 m away from where it should be.
  const std::vector<Pose2> truth = true_square();
  const std::vector<Pose2> initial = biased_odometry(truth, 0.05);
  const Pose2 off = between(truth[7], initial[7]);
  ASSERT_GT(std::hypot(off.x, off.y), 1.5);

  PoseGraph g = loop_graph(truth, initial, 1.0, 1e4);
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.initial_chi2, 1.0);
  EXPECT_LT(r.final_chi2, 1e-12);
  EXPECT_LE(r.iterations, 15);
  for (size_t i = 0; i < truth.size(); ++i) expect_pose_near(truth[i], g.poses()[i], 1e-6, 1e-7);
  EXPECT_LT(g.edge_chi2(7), 1e-12);
}

TEST(PoseGraphTest, InconsistencySpreadsEvenlyOverEqualEdges) {
  // Odometry says 1.1 m a step, the closure 0 -> 3 says 3 m, all with
  // information 1: the loop is 0.3 m inconsistent. Each odometry residual r
  // and the closure's 0.3 - 3r are equally weighted, so the optimum splits
  // the 0.3 m four ways: r = 0.075, steps of 1.025 m, x3 = 3.075 m, every
  // edge's chi2 0.075² = 0.005625, total 0.0225. The start (dead reckoning,
  // x3 = 3.3) puts it all on the closure: chi2 0.3² = 0.09.
  PoseGraph g = line_graph(1.1);
  g.add_edge(make_edge(0, 3, {3.0, 0.0, 0.0}));
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(0.09, r.initial_chi2, 1e-12);
  EXPECT_NEAR(0.0225, r.final_chi2, 1e-12);
  EXPECT_NEAR(1.025, g.poses()[1].x, 1e-9);
  EXPECT_NEAR(2.05, g.poses()[2].x, 1e-9);
  EXPECT_NEAR(3.075, g.poses()[3].x, 1e-9);
  // The solver stops once a step is below 1e-9 m; chi2 is flat to first
  // order at the optimum, each edge's is not (d(r²) = 2r dr = 0.15 dr).
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(0.005625, g.edge_chi2(i), 1e-9);
    EXPECT_NEAR(0.0, g.poses()[static_cast<size_t>(i)].y, 1e-12);
    EXPECT_NEAR(0.0, g.poses()[static_cast<size_t>(i)].theta, 1e-12);
  }
}

TEST(PoseGraphTest, StrongClosureIsKeptAndTheChainTakesTheError) {
  // As above with closure information w = 1e6: minimising 3r² + w(0.3 - 3r)²
  // gives r = 0.3w / (1 + 3w): a closure residual c = 0.3 - 3r =
  // 0.3 / (1 + 3w) = 1e-7 m, x3 = 3 + c (between the closure's 3 and dead
  // reckoning's 3.3), odometry residuals r = 0.1 - c/3.
  PoseGraph g = line_graph(1.1);
  g.add_edge(make_edge(0, 3, {3.0, 0.0, 0.0}, 1e6));
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.final_chi2, r.initial_chi2);
  const double w = 1e6, residual = 0.3 / (1.0 + 3.0 * w);
  EXPECT_NEAR(3.0 + residual, g.poses()[3].x, 1e-9);
  EXPECT_NEAR(w * residual * residual, g.edge_chi2(3), 1e-9);
  const double r_step = 0.1 - residual / 3.0;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r_step * r_step, g.edge_chi2(i), 1e-9);
}

TEST(PoseGraphTest, RotationalInconsistencyAroundASquareIsShared) {
  // Four 10 m sides, every edge (the closure too) measuring a left turn of
  // pi/2 + 0.02 with information 1: the loop over-turns 0.08 rad. The four
  // edges are alike and the error does not depend on the gauge, so the
  // optimum gives each the same residual. Dead reckoning puts it all on the
  // closure; sharing it four ways cuts chi2 to about a quarter.
  const Pose2 side{10.0, 0.0, kPi / 2.0 + 0.02};
  PoseGraph g;
  g.add_node({0.0, 0.0, 0.0});
  for (int i = 1; i < 4; ++i) {
    g.add_node(compose(g.poses().back(), side));
    g.add_edge(make_edge(i - 1, i, side));
  }
  g.add_edge(make_edge(3, 0, side));
  const double closure_before = g.edge_chi2(3);
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(closure_before, r.initial_chi2, 1e-12);
  EXPECT_LT(r.final_chi2, 0.3 * r.initial_chi2);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.final_chi2 / 4.0, g.edge_chi2(i), 1e-6 * r.final_chi2);
}

TEST(PoseGraphTest, HuberKernelResistsAGrossClosure) {
  // Exact 1 m odometry (x3 = 3), a correct closure 0 -> 3 of 3 m, and a
  // wrong one of 8 m (5 m off), information 1, delta = 1. With steps 1 + r:
  //  - least squares: 3r² + (3r)² + (3r - 5)², minimal at r = 5/7:
  //    x3 = 3 + 15/7 = 5.142857 m, pulled 2.14 m off;
  //  - Huber: the wrong edge's residual 5 - 3r > 1 costs 2(5 - 3r) - 1, so
  //    3r² + 9r² + 2(5 - 3r) - 1 is minimal at r = 1/4: x3 = 3.75 m (the
  //    correct closure's residual 0.75 < 1 stays quadratic, as assumed).
  PoseGraphOptions tight;
  tight.min_relative_decrease = 1e-15;  // IRLS converges linearly
  tight.max_iterations = 200;
  for (const bool robust : {false, true}) {
    PoseGraph g = line_graph(1.0);
    g.add_edge(make_edge(0, 3, {3.0, 0.0, 0.0}, 1.0, robust));
    g.add_edge(make_edge(0, 3, {8.0, 0.0, 0.0}, 1.0, robust));
    const PoseGraphResult r = g.optimise(tight);
    EXPECT_TRUE(r.converged);
    const double r_step = robust ? 0.25 : 5.0 / 7.0;
    for (int i = 1; i < 4; ++i) EXPECT_NEAR(i * (1.0 + r_step), g.poses()[static_cast<size_t>(i)].x, 1e-6);
    // Robustified chi2 at the start (x3 = 3): 0 + 0 + 0 + (2*5 - 1) = 9, or 25.
    EXPECT_NEAR(robust ? 9.0 : 25.0, r.initial_chi2, 1e-12);
    const double huber_min = 12.0 * 0.0625 + 2.0 * 4.25 - 1.0;  // 8.25
    const double ls_min = 12.0 * r_step * r_step + (3.0 * r_step - 5.0) * (3.0 * r_step - 5.0);
    EXPECT_NEAR(robust ? huber_min : ls_min, r.final_chi2, 1e-9);
  }

  // The same in 2D: the square (odometry information 100, a correct closure
  // 7 -> 0 of 400) with a second closure 7 -> 0 that is 5 m off (100).
  // Without the kernel it drags the square by about a metre; with it the
  // poses stay within centimetres of the truth. (The correct closure is the
  // stronger, as a scan-matched one is: with equal information both end at
  // the kernel's threshold, where IRLS converges slowly.)
  const std::vector<Pose2> truth = true_square();
  double worst[2] = {0.0, 0.0};
  for (const bool robust : {false, true}) {
    PoseGraph g = loop_graph(truth, biased_odometry(truth, 0.05), 100.0, 400.0, robust);
    Pose2 wrong = between(truth[7], truth[0]);
    wrong.y += 5.0;
    g.add_edge(make_edge(7, 0, wrong, 100.0, robust));
    const PoseGraphResult r = g.optimise();
    EXPECT_TRUE(r.converged);
    for (size_t i = 0; i < truth.size(); ++i) {
      const Pose2 d = between(truth[i], g.poses()[i]);
      worst[robust ? 1 : 0] = std::max(worst[robust ? 1 : 0], std::hypot(d.x, d.y));
    }
  }
  EXPECT_GT(worst[0], 0.5);
  EXPECT_LT(worst[1], 0.05);
  EXPECT_LT(worst[1], 0.05 * worst[0]);
}

TEST(PoseGraphTest, AnglesWrapAroundPi) {
  // Across the cut: headings pi - 0.05 and -pi + 0.05 are 0.1 rad apart, and
  // a measured turn of 0.1 rad between them has zero error (not 2pi - 0.1).
  PoseGraph cut;
  cut.add_node({0.0, 0.0, kPi - 0.05});
  cut.add_node(compose(cut.poses()[0], {1.0, 0.0, 0.1}));
  ASSERT_LT(cut.poses()[1].theta, -kPi + 0.1);
  cut.add_edge(make_edge(0, 1, {1.0, 0.0, 0.1}));
  EXPECT_LT(cut.edge_chi2(0), 1e-20);

  // A small loop about heading pi: 6 nodes turning 0.15, 0.15, -0.3, -0.3,
  // 0.15 rad from heading pi - 0.2, so the headings cross pi and back, plus
  // a closure. All edges are consistent with the truth; the initial guess
  // shifts each heading by ±0.12 rad, pushing several across the cut the
  // other way. The optimum is the truth, node 0 fixed.
  std::vector<Pose2> truth{{3.0, -2.0, kPi - 0.2}};
  for (const double turn : {0.15, 0.15, -0.3, -0.3, 0.15})
    truth.push_back(compose(truth.back(), {2.0, 0.3, turn}));
  std::vector<Pose2> initial = truth;
  for (size_t i = 1; i < initial.size(); ++i) {
    initial[i].theta = normalize_angle(initial[i].theta + (i % 2 ? 0.12 : -0.12));
    initial[i].x += 0.1;
  }
  PoseGraph g = loop_graph(truth, initial, 1.0, 10.0);
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.final_chi2, 1e-12);
  for (size_t i = 0; i < truth.size(); ++i) expect_pose_near(truth[i], g.poses()[i], 1e-7, 1e-8);
}

TEST(PoseGraphTest, FixedNodesStayFixed) {
  // 1.1 m odometry steps between x0 = 0 and x3 = 3, both ends fixed: the
  // three steps share the 0.3 m equally (residual -0.1 each, chi2 0.03), so
  // x1 = 1, x2 = 2, and the fixed nodes do not move at all.
  PoseGraph g;
  for (const double x : {0.0, 1.1, 2.2, 3.0}) g.add_node({x, 0.0, 0.0});
  for (int i = 0; i < 3; ++i) g.add_edge(make_edge(i, i + 1, {1.1, 0.0, 0.0}));
  EXPECT_TRUE(g.is_fixed(0));
  EXPECT_FALSE(g.is_fixed(3));
  g.set_fixed(3);
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(0.0, g.poses()[0].x);
  EXPECT_EQ(3.0, g.poses()[3].x);
  EXPECT_EQ(0.0, g.poses()[3].y);
  EXPECT_EQ(0.0, g.poses()[3].theta);
  EXPECT_NEAR(1.0, g.poses()[1].x, 1e-9);
  EXPECT_NEAR(2.0, g.poses()[2].x, 1e-9);
  EXPECT_NEAR(0.03, r.final_chi2, 1e-12);

  // Node 0 may be released and another fixed instead: with only node 2
  // fixed (at x2 = 2), the others follow the 1.1 m steps exactly: x0 = -0.2,
  // x1 = 0.9, x3 = 3.1.
  g.set_fixed(0, false);
  g.set_fixed(3, false);
  g.set_fixed(2);
  EXPECT_FALSE(g.is_fixed(0));
  const Pose2 x2 = g.poses()[2];
  const PoseGraphResult r2 = g.optimise();
  EXPECT_TRUE(r2.converged);
  EXPECT_EQ(x2.x, g.poses()[2].x);
  EXPECT_EQ(x2.theta, g.poses()[2].theta);
  EXPECT_NEAR(-0.2, g.poses()[0].x, 1e-9);
  EXPECT_NEAR(0.9, g.poses()[1].x, 1e-9);
  EXPECT_NEAR(3.1, g.poses()[3].x, 1e-9);
  EXPECT_LT(r2.final_chi2, 1e-18);
}

TEST(PoseGraphTest, BadInputThrowsAndLeavesTheGraphAlone) {
  PoseGraph g;
  g.add_node({0.0, 0.0, 0.0});
  g.add_node({1.0, 0.0, 0.0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(g.add_edge(make_edge(0, 2, {1, 0, 0})), std::invalid_argument);
  EXPECT_THROW(g.add_edge(make_edge(-1, 1, {1, 0, 0})), std::invalid_argument);
  EXPECT_THROW(g.add_edge(make_edge(1, 1, {1, 0, 0})), std::invalid_argument);
  EXPECT_THROW(g.add_edge(make_edge(0, 1, {inf, 0, 0})), std::invalid_argument);
  EXPECT_THROW(g.add_edge(make_edge(0, 1, {1, 0, 0}, nan)), std::invalid_argument);
  PoseGraphEdge e = make_edge(0, 1, {1, 0, 0});
  e.information(0, 1) = 0.5;  // not symmetric
  EXPECT_THROW(g.add_edge(e), std::invalid_argument);
  e.information = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();  // indefinite
  EXPECT_THROW(g.add_edge(e), std::invalid_argument);
  e.information << 1, 2, 0, 2, 1, 0, 0, 0, 1;  // symmetric, eigenvalues 3, 1, -1
  EXPECT_THROW(g.add_edge(e), std::invalid_argument);
  EXPECT_THROW(g.add_node({nan, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(g.set_fixed(2), std::out_of_range);
  EXPECT_THROW(g.edge_chi2(0), std::out_of_range);
  EXPECT_EQ(2u, g.node_count());
  EXPECT_EQ(0u, g.edge_count());

  // Semidefinite information is allowed: zero, or blind to the angle.
  e.information = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();
  EXPECT_EQ(0, g.add_edge(e));
  e.information.setZero();
  EXPECT_EQ(1, g.add_edge(e));
  PoseGraphOptions bad;
  bad.huber_delta = 0.0;
  EXPECT_THROW(g.optimise(bad), std::invalid_argument);
}

TEST(PoseGraphTest, NothingToDoReturnsAtOnce) {
  // No edges.
  PoseGraph empty;
  EXPECT_TRUE(empty.optimise().converged);
  PoseGraph g;
  g.add_node({1.0, 2.0, 3.0});
  g.add_node({4.0, 5.0, -3.0});
  PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(0, r.iterations);
  EXPECT_EQ(0.0, r.final_chi2);

  // Only fixed nodes: a 1 m inconsistent edge is reported but nothing moves.
  g.set_fixed(1);
  g.add_edge(make_edge(0, 1, between(g.poses()[0], {5.0, 5.0, -3.0})));
  r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(0, r.iterations);
  EXPECT_NEAR(1.0, r.initial_chi2, 1e-12);
  EXPECT_EQ(r.initial_chi2, r.final_chi2);
  EXPECT_EQ(4.0, g.poses()[1].x);
}

TEST(PoseGraphTest, UnconstrainedNodesStayPutWithoutNaN) {
  // The line with 0.3 m of inconsistency, plus: node 4 that no edge touches,
  // nodes 5 -> 6 joined to each other but to nothing fixed (their edge is
  // 0.5 m off), and node 7 reached only by a zero-information edge. The
  // line solves as before; 4 and 7 do not move; 5 keeps its place (the
  // anchor of its part) and 6 moves to satisfy its edge.
  PoseGraph g = line_graph(1.1);
  g.add_edge(make_edge(0, 3, {3.0, 0.0, 0.0}));
  g.add_node({7.0, 8.0, 0.5});
  g.add_node({-3.0, 1.0, 0.0});
  g.add_node({-2.0, 1.0, 0.0});
  g.add_node({9.0, 9.0, 1.0});
  g.add_edge(make_edge(5, 6, {1.5, 0.0, 0.0}));
  g.add_edge(make_edge(3, 7, {0.0, 0.0, 0.0}, 0.0));
  const std::vector<Pose2> before = g.poses();
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(3.075, g.poses()[3].x, 1e-9);
  for (const size_t i : {4u, 5u, 7u}) {
    EXPECT_EQ(before[i].x, g.poses()[i].x);
    EXPECT_EQ(before[i].y, g.poses()[i].y);
    EXPECT_EQ(before[i].theta, g.poses()[i].theta);
  }
  expect_pose_near({-1.5, 1.0, 0.0}, g.poses()[6], 1e-9, 1e-9);
  EXPECT_NEAR(0.0225, r.final_chi2, 1e-12);
}

TEST(PoseGraphTest, DeterministicAndMemoryCounted) {
  // Two identical graphs, bitwise-identical results.
  const std::vector<Pose2> truth = true_square();
  PoseGraph a = loop_graph(truth, biased_odometry(truth, 0.07), 2.0, 50.0);
  PoseGraph b = loop_graph(truth, biased_odometry(truth, 0.07), 2.0, 50.0);
  Pose2 off = between(truth[3], truth[0]);
  off.x += 0.7;
  a.add_edge(make_edge(3, 0, off, 5.0, true));
  b.add_edge(make_edge(3, 0, off, 5.0, true));
  const PoseGraphResult ra = a.optimise(), rb = b.optimise();
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.final_chi2, rb.final_chi2);
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_EQ(a.poses()[i].x, b.poses()[i].x);
    EXPECT_EQ(a.poses()[i].y, b.poses()[i].y);
    EXPECT_EQ(a.poses()[i].theta, b.poses()[i].theta);
  }
  EXPECT_GE(a.memory_bytes(), 8 * sizeof(Pose2) + 9 * sizeof(PoseGraphEdge));
  EXPECT_EQ(0u, PoseGraph().memory_bytes());
}

TEST(PoseGraphTest, LongChainAroundACircleCloses) {
  // 2000 nodes 0.1 m apart around a circle of circumference 200 m, each step
  // turning 2pi/2000 (the closure 1999 -> 0 is one such step). Dead
  // reckoning over-turns 1e-4 rad a step (0.2 rad in all, the loop open by
  // metres); every edge is true, so the optimum is the circle itself.
  const int n = 2000;
  const Pose2 step{0.1, 0.0, 2.0 * kPi / n};
  std::vector<Pose2> truth{{0.0, 0.0, 0.0}};
  for (int i = 1; i < n; ++i) truth.push_back(compose(truth.back(), step));
  const std::vector<Pose2> initial = biased_odometry(truth, 1e-4);
  const Pose2 open = between(initial.back(), initial.front());
  ASSERT_GT(std::hypot(open.x - step.x, open.y - step.y), 1.0);

  PoseGraph g = loop_graph(truth, initial, 100.0, 1e4);
  const PoseGraphResult r = g.optimise();
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.final_chi2, 1e-9);
  EXPECT_LT(g.edge_chi2(n - 1), 1e-10);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const Pose2 d = between(truth[static_cast<size_t>(i)], g.poses()[static_cast<size_t>(i)]);
    worst = std::max(worst, std::hypot(d.x, d.y));
  }
  EXPECT_LT(worst, 1e-5);
}

}  // namespace
}  // namespace rbpf
