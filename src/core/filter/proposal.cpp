#include "core/filter/proposal.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace rbpf {
namespace {

int half_count(double range, double step) {
  return step > 0.0 ? static_cast<int>(std::floor(range / step + 1e-9)) : 0;
}

double log_prior(const MotionPrior& prior, const Pose2& x) {
  const Pose2 d = between(prior.mean, x);
  const double a = d.x / prior.sigma.x(), b = d.y / prior.sigma.y(), c = d.theta / prior.sigma.z();
  return -0.5 * (a * a + b * b + c * c);
}

}  // namespace

Proposal gaussian_proposal(const ScanMatcher& matcher, const GridMap& map, const Pose2& mode,
                           const MotionPrior& prior, const ScanPoints& scan,
                           const ProposalOptions& p) {
  const int nl = half_count(p.llsamplerange, p.llsamplestep);
  const int na = half_count(p.lasamplerange, p.lasamplestep);
  struct Sample {
    Eigen::Vector3d offset;  // from the mode: x, y, θ
    double log_tau;
  };
  std::vector<Sample> samples;
  samples.reserve(static_cast<size_t>((2 * nl + 1) * (2 * nl + 1) * (2 * na + 1)));
  double max_log_tau = -std::numeric_limits<double>::infinity();
  for (int ix = -nl; ix <= nl; ++ix)
    for (int iy = -nl; iy <= nl; ++iy)
      for (int it = -na; it <= na; ++it) {
        const Eigen::Vector3d o(ix * p.llsamplestep, iy * p.llsamplestep, it * p.lasamplestep);
        const Pose2 x{mode.x + o.x(), mode.y + o.y(), normalize_angle(mode.theta + o.z())};
        const double lt = matcher.score_and_likelihood(map, x, scan).log_likelihood + log_prior(prior, x);
        samples.push_back({o, lt});
        max_log_tau = std::max(max_log_tau, lt);
      }

  Proposal out;
  out.samples = static_cast<int>(samples.size());
  double eta = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Sample& s : samples) {
    const double tau = std::exp(s.log_tau - max_log_tau);
    eta += tau;
    mean += tau * s.offset;
  }
  mean /= eta;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Sample& s : samples) {
    const Eigen::Vector3d d = s.offset - mean;
    cov += std::exp(s.log_tau - max_log_tau) * d * d.transpose();
  }
  out.covariance = cov / eta;
  out.mean = {mode.x + mean.x(), mode.y + mean.y(), normalize_angle(mode.theta + mean.z())};
  out.log_eta = max_log_tau + std::log(eta);
  return out;
}

Pose2 draw_from(const Proposal& proposal, RandomStream& rng) {
  // Σ = L Lᵀ; a tiny jitter keeps a degenerate (rank-deficient) Σ factorable.
  const Eigen::Matrix3d jitter = Eigen::Vector3d(1e-12, 1e-12, 1e-12).asDiagonal();
  const Eigen::LLT<Eigen::Matrix3d> llt(proposal.covariance + jitter);
  if (llt.info() != Eigen::Success) return proposal.mean;
  const Eigen::Vector3d z(rng.gaussian(), rng.gaussian(), rng.gaussian());
  const Eigen::Vector3d d = llt.matrixL() * z;
  return {proposal.mean.x + d.x(), proposal.mean.y + d.y(),
          normalize_angle(proposal.mean.theta + d.z())};
}

}  // namespace rbpf
