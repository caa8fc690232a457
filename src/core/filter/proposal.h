// The improved proposal of Grisetti et al. (2007): a Gaussian fitted to the
// observation likelihood times the motion prior around the scan-match mode.
//
// Around the scan matcher's mode x̂ take the K points x_j of a small grid
// (±linear_range_m in x and y, ±angular_range_rad in θ, at the given steps).
// With τ_j = p(z | m, x_j) p(x_j | x_{t-1}, u_t):
//     μ = Σ τ_j x_j / η,   Σ = Σ τ_j (x_j - μ)(x_j - μ)ᵀ / η,   η = Σ τ_j
// the proposal is N(μ, Σ), a particle's new pose is drawn from it, and its
// weight is multiplied by η. The motion prior is a Gaussian around
// x_{t-1} ⊕ u_t with the motion model's standard deviations (in the robot
// frame), never narrower than the sampling grid.
#pragma once

#include <Eigen/Core>

#include "core/map/grid_map.h"
#include "core/filter/proposal_options.h"
#include "core/common/pose.h"
#include "core/common/random_stream.h"
#include "core/matching/scan_matcher.h"
#include "core/map/scan_points.h"

namespace rbpf {


struct MotionPrior {
  Pose2 mean;              // x_{t-1} ⊕ u_t
  Eigen::Vector3d sigma;   // std in the frame of `mean`: forward, left, θ
};

struct Proposal {
  Pose2 mean;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // x, y, θ in the map frame
  double log_eta = 0.0;    // log Σ τ_j: the weight factor
  int samples = 0;
};

Proposal gaussian_proposal(const ScanMatcher& matcher, const GridMap& map, const Pose2& mode,
                           const MotionPrior& prior, const ScanPoints& scan,
                           const ProposalOptions& params);

// A draw from N(mean, covariance).
Pose2 draw_from(const Proposal& proposal, RandomStream& rng);

}  // namespace rbpf
