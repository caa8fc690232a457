// The improved proposal's Gaussian fit on likelihoods whose grid sums can be
// worked out by hand. The grid is 3 x 3 x 3: offsets -s, 0, +s in x and y
// (s = 0.01 m) and -a, 0, +a in theta (a = 0.005 rad). Two kinds of factor:
// - the motion prior with a huge sigma is flat (its log is ~1e-17), and one
//   sigma equal to the step weighs the offsets by exp(-k^2 / 2), k the
//   offset from the prior's mean in steps;
// - the likelihood of one beam ending at the laser itself, on a map whose
//   only endpoint is at the mode: the endpoint is the robot's position
//   whatever the heading, so d^2 = dx^2 + dy^2 and log p = -d^2 / lsigma;
//   with lsigma = s^2 an offset of one step weighs e^-1, and the heading is
//   flat.
#include "core/filter/proposal.h"

#include <cmath>

#include <gtest/gtest.h>

namespace rbpf {
namespace {

constexpr double kStep = 0.01;
constexpr double kTurn = 0.005;
constexpr double kFlat = 1e6;
// The armhf build's matcher scores in single precision (a beam's distance to
// about 1e-7 relative), so the likelihoods, and the fits made of them, are
// held to what that allows; elsewhere they agree far closer.
constexpr double kMeanTol = 1e-8;      // m, rad
constexpr double kRelTol = 1e-6;       // relative, for the variances
constexpr double kLogEtaTol = 1e-6;

ProposalOptions grid() {
  ProposalOptions p;
  p.llsamplerange = kStep;
  p.llsamplestep = kStep;
  p.lasamplerange = kTurn;
  p.lasamplestep = kTurn;
  return p;
}

ScanPoints beam_at_the_laser() {
  ScanPoints s;
  s.hits.push_back({0.0, 0.0, 0.0, 0.0});
  s.matched = s.hits;
  return s;
}

ScanMatcher matcher() {
  ScanMatcherOptions p;
  p.lsigma = kStep * kStep;
  return ScanMatcher(p);
}

// Variance of the offsets -d, 0, +d weighed w, 1, w.
double three_point_variance(double d, double w) { return 2 * d * d * w / (1 + 2 * w); }

TEST(ProposalTest, AFlatPriorAndAGaussianLikelihoodGiveItsFit) {
  GridMap map(0.05);
  const Pose2 mode{1.0, 2.0, 0.3};
  map.add_endpoint(mode.x, mode.y);  // cell (20, 40), the mode at its centre
  const MotionPrior prior{mode, Eigen::Vector3d(kFlat, kFlat, kFlat)};
  const Proposal p = gaussian_proposal(matcher(), map, mode, prior, beam_at_the_laser(), grid());
  EXPECT_EQ(p.samples, 27);
  // Symmetric about the mode in every axis: the mean is the mode.
  EXPECT_NEAR(p.mean.x, mode.x, kMeanTol);
  EXPECT_NEAR(p.mean.y, mode.y, kMeanTol);
  EXPECT_NEAR(p.mean.theta, mode.theta, kMeanTol);
  const double w = std::exp(-1.0);
  EXPECT_NEAR(p.covariance(0, 0), three_point_variance(kStep, w), kRelTol * three_point_variance(kStep, w));
  EXPECT_NEAR(p.covariance(1, 1), three_point_variance(kStep, w), kRelTol * three_point_variance(kStep, w));
  EXPECT_NEAR(p.covariance(2, 2), three_point_variance(kTurn, 1.0), kRelTol * three_point_variance(kTurn, 1.0));  // 2 a^2 / 3
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_NEAR(p.covariance(i, j), 0.0, 1e-15) << i << ", " << j;
      }
  // eta = (1 + 2 e^-1)^2 x 3, the mode's tau being exp(0) = 1.
  EXPECT_NEAR(p.log_eta, 2 * std::log(1 + 2 * w) + std::log(3.0), kLogEtaTol);
}

TEST(ProposalTest, ThePriorPullsTheMeanTowardsItsOwn) {
  const GridMap empty(0.05);
  const ScanPoints no_beams;  // log p(z | x) = 0 everywhere
  const Pose2 mode{0.0, 0.0, 0.0};
  // The prior's mean one step ahead in x, with sigma = one step there: the
  // offsets -s, 0, +s are 2, 1 and 0 steps from it, weighed e^-2, e^-0.5, 1.
  const MotionPrior prior{{kStep, 0.0, 0.0}, Eigen::Vector3d(kStep, kFlat, kFlat)};
  const Proposal p = gaussian_proposal(matcher(), empty, mode, prior, no_beams, grid());
  const double w_back = std::exp(-2.0), w_mode = std::exp(-0.5);
  const double eta_x = w_back + w_mode + 1.0;
  const double mean_x = kStep * (1.0 - w_back) / eta_x;
  EXPECT_NEAR(p.mean.x, mean_x, kMeanTol);
  EXPECT_NEAR(p.mean.y, 0.0, kMeanTol);
  EXPECT_NEAR(p.mean.theta, 0.0, kMeanTol);
  const double var_x = (w_back * (-kStep - mean_x) * (-kStep - mean_x) + w_mode * mean_x * mean_x +
                        (kStep - mean_x) * (kStep - mean_x)) / eta_x;
  EXPECT_NEAR(p.covariance(0, 0), var_x, kRelTol * var_x);
  EXPECT_NEAR(p.covariance(1, 1), three_point_variance(kStep, 1.0), kRelTol * three_point_variance(kStep, 1.0));
  // The largest tau is 1 (at +s): eta = eta_x x 3 x 3.
  EXPECT_NEAR(p.log_eta, std::log(eta_x * 9.0), kLogEtaTol);
}

TEST(ProposalTest, ThePriorsSigmasAreInItsOwnFrame) {
  const GridMap empty(0.05);
  const ScanPoints no_beams;
  // Facing +y: "forward" is the map's +y. The same pull as above, now in y.
  const Pose2 mode{0.0, 0.0, kPi / 2};
  const MotionPrior prior{{0.0, kStep, kPi / 2}, Eigen::Vector3d(kStep, kFlat, kFlat)};
  const Proposal p = gaussian_proposal(matcher(), empty, mode, prior, no_beams, grid());
  const double w_back = std::exp(-2.0), w_mode = std::exp(-0.5);
  EXPECT_NEAR(p.mean.x, 0.0, kMeanTol);
  EXPECT_NEAR(p.mean.y, kStep * (1.0 - w_back) / (w_back + w_mode + 1.0), kMeanTol);
  EXPECT_NEAR(p.mean.theta, kPi / 2, kMeanTol);
}

TEST(ProposalTest, ANoughtRangeGridIsTheModeAlone) {
  const GridMap empty(0.05);
  ProposalOptions params;
  params.llsamplerange = 0.0;
  params.lasamplerange = 0.0;
  const Pose2 mode{0.5, -0.5, 1.0};
  const MotionPrior prior{mode, Eigen::Vector3d(kFlat, kFlat, kFlat)};
  const Proposal p = gaussian_proposal(matcher(), empty, mode, prior, ScanPoints{}, params);
  EXPECT_EQ(p.samples, 1);
  EXPECT_EQ(p.mean.x, mode.x);
  EXPECT_EQ(p.mean.y, mode.y);
  EXPECT_EQ(p.mean.theta, mode.theta);
  EXPECT_TRUE(p.covariance.isZero());
}

TEST(ProposalTest, DrawsFollowTheCovariance) {
  Proposal p;
  p.mean = {1.0, -1.0, 0.0};
  p.covariance.diagonal() << 0.04, 0.01, 0.0025;  // sigmas 0.2, 0.1, 0.05
  RandomStream rng(3, 0, 0);
  const int n = 20000;
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const Pose2 d = draw_from(p, rng);
    const double v[3] = {d.x - p.mean.x, d.y - p.mean.y, d.theta - p.mean.theta};
    for (int k = 0; k < 3; ++k) {
      sum[k] += v[k];
      sum2[k] += v[k] * v[k];
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double sigma = std::sqrt(p.covariance(k, k));
    EXPECT_NEAR(sum[k] / n, 0.0, 4 * sigma / std::sqrt(n)) << k;  // 4 standard errors
    EXPECT_NEAR(sum2[k] / n, p.covariance(k, k), 0.05 * p.covariance(k, k)) << k;
  }
}

TEST(ProposalTest, ACovarianceThatIsNoCovarianceDrawsTheMean) {
  Proposal p;
  p.mean = {1.0, 2.0, 3.0};
  p.covariance.diagonal() << -1.0, 1.0, 1.0;  // not positive definite: no Cholesky factor
  RandomStream rng(1, 0, 0);
  const Pose2 d = draw_from(p, rng);
  EXPECT_EQ(d.x, 1.0);
  EXPECT_EQ(d.y, 2.0);
  EXPECT_EQ(d.theta, 3.0);
}

}  // namespace
}  // namespace rbpf
