// PoseGraph: a sparse 2D pose-graph optimiser (graph-based SLAM back end).
//
// Nodes are robot poses x_i = (x, y, θ) in the world; an edge i → j holds a
// measurement z_ij of x_j seen from x_i (what between(x_i, x_j) should be) and
// the information Ω_ij of its error. optimise() moves the free poses to
// minimise the sum over edges of ρ(e_ij' Ω_ij e_ij), the SE(2) least-squares
// problem of Grisetti et al. (2010), "A tutorial on graph-based SLAM", as
// solved by g2o (Kümmerle et al. 2011):
//
//   e_ij = t2v( Z_ij⁻¹ · (X_i⁻¹ · X_j) ) = between(z_ij, between(x_i, x_j)),
//   with the angle normalised to (-pi, pi]. Writing R_i = R(θ_i),
//   R_z = R(θ_z), t for translations:
//     e_t = R_zᵀ (R_iᵀ (t_j - t_i) - t_z),     e_θ = θ_j - θ_i - θ_z.
//   Its Jacobians with respect to additive increments of (x, y, θ):
//     A_ij = ∂e/∂x_i = [ -R_zᵀ R_iᵀ   R_zᵀ (∂R_iᵀ/∂θ_i) (t_j - t_i) ]
//                      [  0   0                 -1                ]
//     B_ij = ∂e/∂x_j = [  R_zᵀ R_iᵀ   0 ]
//                      [  0   0       1 ]
//
// Each iteration linearises every edge, assembles the normal equations
// H Δ = -b (H = Σ Jᵀ w Ω J, b = Σ Jᵀ w Ω e, in 3x3 blocks, over the free
// nodes only: fixed nodes are not unknowns) as a sparse matrix, and solves
// (H + λI) Δ = -b by sparse LDLᵀ: Levenberg–Marquardt, a step is kept only
// when the robustified chi2 falls, else λ grows and the step is retried.
// Free angles are renormalised after each step.
//
// Robust edges use the Huber kernel on the Mahalanobis distance
// d = sqrt(e' Ω e): ρ(d²) = d² for d <= δ, else 2δd - δ², minimised by
// iteratively reweighted least squares (weight w = 1 for d <= δ, else δ/d,
// fixed within one linearisation). Plain edges have w = 1.
//
// Contract:
//  - Information is of the error e_ij above: its translation part is in the
//    frame of the measured x_j (x_i ⊕ z_ij), so a translation covariance Σ_t
//    given in x_i's frame becomes R_zᵀ Σ_t⁻¹ R_z; isotropic translation
//    information is the same in either frame. Units: 1/m² and 1/rad².
//  - Node 0 is fixed when added (the gauge: the problem is invariant to a
//    rigid motion of the whole graph); any set of nodes may be fixed. A
//    connected part of the graph (through edges with non-zero information)
//    that holds no fixed node is anchored at its lowest-index node for the
//    solve, so a node no edge touches stays where it is. Other singular
//    directions (rank-deficient information) are kept definite by the
//    damping λ > 0, and do not move since their gradient is zero.
//  - Deterministic: no threads, no randomness; the same graph gives bitwise
//    the same poses.
//  - optimise() allocates its linear system while it runs and frees it
//    before returning; memory_bytes() counts only what the graph holds.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/common/pose.h"

namespace rbpf {

struct PoseGraphEdge {
  int from = 0, to = 0;  // node indices
  Pose2 measurement;     // between(x_from, x_to) as measured (x_to seen from x_from)
  // Of the error (dx, dy, dθ), a symmetric positive semidefinite matrix; see
  // the contract above for its frame.
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  bool robust = false;  // apply the robust kernel (loop closures); odometry-chain edges are plain least squares
};

struct PoseGraphOptions {
  int max_iterations = 30;              // linearisations, each with its damping retries
  double huber_delta = 1.0;             // Huber kernel threshold on the Mahalanobis distance sqrt(e' Ω e); > 0
  double min_relative_decrease = 1e-9;  // stop when chi2 falls by less than this fraction
};

struct PoseGraphResult {
  int iterations = 0;         // linearisations done
  double initial_chi2 = 0.0;  // Σ robustified e' Ω e at the start
  double final_chi2 = 0.0;
  // True when chi2 stopped falling (relative decrease below the option, a
  // negligible step, or no damped step lowering it) or there was nothing to
  // do; false when max_iterations ran out first or the solver failed (then
  // the poses are as they were before optimise()).
  bool converged = false;
};

class PoseGraph {
 public:
  // Returns its index (0, 1, ...). Throws std::invalid_argument for a
  // non-finite pose. The angle is stored normalised.
  int add_node(const Pose2& initial);
  // Returns its index. Throws std::invalid_argument for a bad node index,
  // from == to, a non-finite measurement, or an information matrix that is
  // not finite, symmetric (to 1e-9 relative; stored symmetrised) and
  // positive semidefinite (to 1e-9 of its largest eigenvalue).
  int add_edge(const PoseGraphEdge& edge);
  // Node 0 is fixed by default (gauge freedom); any set can be fixed.
  // Throws std::out_of_range for a bad index.
  void set_fixed(int node, bool fixed = true);
  bool is_fixed(int node) const;  // throws std::out_of_range for a bad index

  // Throws std::invalid_argument unless options.huber_delta > 0. Returns at
  // once (converged, no iterations) when there is no edge or no free node.
  PoseGraphResult optimise(const PoseGraphOptions& options = {});

  const std::vector<Pose2>& poses() const { return poses_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  size_t node_count() const { return poses_.size(); }
  size_t edge_count() const { return edges_.size(); }

  // e' Ω e of one edge at the current poses, no kernel. Throws
  // std::out_of_range for a bad index.
  double edge_chi2(int edge) const;
  // Bytes held by nodes and edges (capacity based), for the memory budget.
  size_t memory_bytes() const;

 private:
  // Per node: fixed, or the anchor of a part with no fixed node.
  std::vector<unsigned char> held_nodes() const;

  std::vector<Pose2> poses_;
  std::vector<unsigned char> fixed_;  // per node; not vector<bool>, whose capacity is in bits
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace rbpf
