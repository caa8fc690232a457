#include "core/backend/pose_graph.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>

namespace rbpf {
namespace {

// A step that moves no pose by more than this (metres or radians) is taken as
// zero, and not applied: far below any sensor's resolution, yet above the
// rounding of coordinates up to 1000 km (an ulp of 1e6 is 1.2e-10).
constexpr double kNegligibleStep = 1e-9;
// Initial damping, relative to the largest diagonal entry of H: almost a
// Gauss–Newton step, which converges quadratically on pose graphs from an
// odometry guess; the damping grows only when a step fails.
constexpr double kInitialDamping = 1e-10;
// Bounds of the damping, relative to the same scale. The floor keeps H + λI
// factorisable where rank-deficient information leaves H singular, yet
// stays near the smallest curvature of long chains under strong closures
// (~1e-13 of the largest: 5000 nodes, closures 1e6 times the odometry's
// information), so it does not slow them down. Parts of the graph with no
// fixed node are anchored rather than damped (held_nodes).
constexpr double kMinDamping = 1e-15;
constexpr double kMaxDamping = 1e12;
// Damped retries of one linearisation (λ grows 2x, 4x, 8x, ... between
// them) before the poses count as a minimum.
constexpr int kMaxRetries = 12;

bool finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

Eigen::Vector3d edge_error(const PoseGraphEdge& edge, const Pose2& xi, const Pose2& xj) {
  const Pose2 e = between(edge.measurement, between(xi, xj));
  return {e.x, e.y, e.theta};
}

double mahalanobis2(const PoseGraphEdge& edge, const Eigen::Vector3d& e) {
  // Semidefinite information may round to a tiny negative value.
  return std::max(0.0, e.dot(edge.information * e));
}

// Huber ρ(s) on s = d², and its IRLS weight ρ'(s).
double robust_cost(double s, double delta) {
  return s <= delta * delta ? s : 2.0 * delta * std::sqrt(s) - delta * delta;
}
double robust_weight(double s, double delta) {
  return s <= delta * delta ? 1.0 : delta / std::sqrt(s);
}

double total_chi2(const std::vector<PoseGraphEdge>& edges, const std::vector<Pose2>& poses,
                  double delta) {
  double sum = 0.0;
  for (const PoseGraphEdge& edge : edges) {
    const double s = mahalanobis2(edge, edge_error(edge, poses[edge.from], poses[edge.to]));
    sum += edge.robust ? robust_cost(s, delta) : s;
  }
  return sum;
}

// H (lower triangle, as SimplicialLDLT reads it) and b of one linearisation.
// The sparsity pattern depends only on the graph: every edge's blocks and
// every unknown's diagonal are written, zero or not, in the same order each
// time. So the first linearisation builds H from triplets and records where
// each entry landed; later ones add straight into those places, and one
// symbolic analysis serves every iteration.
class NormalEquations {
 public:
  explicit NormalEquations(int unknowns) : h(unknowns, unknowns), b(unknowns) {}

  void begin() {
    b.setZero();
    next_ = 0;
    if (built()) std::fill(h.valuePtr(), h.valuePtr() + h.nonZeros(), 0.0);
    for (int k = 0; k < static_cast<int>(b.size()); ++k) add(k, k, 0.0);
  }
  // Block m at (row, col), row >= col; a diagonal block adds its lower half.
  void add_block(int row, int col, const Eigen::Matrix3d& m, bool diagonal) {
    for (int c = 0; c < 3; ++c)
      for (int r = diagonal ? c : 0; r < 3; ++r) add(row + r, col + c, m(r, c));
  }
  void end() {
    if (built()) return;
    h.setFromTriplets(triplets_.begin(), triplets_.end());
    h.makeCompressed();
    slots_.reserve(triplets_.size());
    for (const Eigen::Triplet<double>& t : triplets_) {
      const int* first = h.innerIndexPtr() + h.outerIndexPtr()[t.col()];
      const int* last = h.innerIndexPtr() + h.outerIndexPtr()[t.col() + 1];
      slots_.push_back(static_cast<int>(std::lower_bound(first, last, t.row()) - h.innerIndexPtr()));
    }
    Triplets().swap(triplets_);
  }
  // Where unknown k's diagonal lies in h.valuePtr() (written first by begin()).
  int diagonal_slot(int k) const { return slots_[static_cast<size_t>(k)]; }

  Eigen::SparseMatrix<double> h;
  Eigen::VectorXd b;

 private:
  using Triplets = std::vector<Eigen::Triplet<double>>;
  bool built() const { return !slots_.empty(); }
  void add(int row, int col, double v) {
    if (built()) h.valuePtr()[slots_[next_++]] += v;
    else triplets_.emplace_back(row, col, v);
  }

  Triplets triplets_;
  std::vector<int> slots_;
  size_t next_ = 0;
};

// Linearises every edge at `poses` into H and b. column[i] is node i's first
// unknown, -1 when it is held.
void linearise(const std::vector<PoseGraphEdge>& edges, const std::vector<Pose2>& poses,
               const std::vector<int>& column, double delta, NormalEquations& eq) {
  eq.begin();
  for (const PoseGraphEdge& edge : edges) {
    const int ci = column[edge.from], cj = column[edge.to];
    if (ci < 0 && cj < 0) continue;
    const Pose2& xi = poses[edge.from];
    const Pose2& xj = poses[edge.to];
    const Eigen::Vector3d e = edge_error(edge, xi, xj);
    const double w = edge.robust ? robust_weight(mahalanobis2(edge, e), delta) : 1.0;
    const Eigen::Matrix3d omega = w * edge.information;

    const double si = std::sin(xi.theta), co = std::cos(xi.theta);
    const double sz = std::sin(edge.measurement.theta), cz = std::cos(edge.measurement.theta);
    Eigen::Matrix2d rzt, rit, drit;  // R_zᵀ, R_iᵀ, ∂R_iᵀ/∂θ_i
    rzt << cz, sz, -sz, cz;
    rit << co, si, -si, co;
    drit << -si, co, -co, -si;
    const Eigen::Vector2d dt(xj.x - xi.x, xj.y - xi.y);
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), bj = Eigen::Matrix3d::Zero();
    a.topLeftCorner<2, 2>() = -rzt * rit;
    a.topRightCorner<2, 1>() = rzt * drit * dt;
    a(2, 2) = -1.0;
    bj.topLeftCorner<2, 2>() = rzt * rit;
    bj(2, 2) = 1.0;

    const Eigen::Matrix3d at_omega = a.transpose() * omega, bt_omega = bj.transpose() * omega;
    if (ci >= 0) {
      eq.add_block(ci, ci, at_omega * a, true);
      eq.b.segment<3>(ci) += at_omega * e;
    }
    if (cj >= 0) {
      eq.add_block(cj, cj, bt_omega * bj, true);
      eq.b.segment<3>(cj) += bt_omega * e;
    }
    if (ci >= 0 && cj >= 0) {
      if (ci > cj) eq.add_block(ci, cj, at_omega * bj, false);
      else eq.add_block(cj, ci, bt_omega * a, false);
    }
  }
  eq.end();
}

// Each node's first unknown (-1 when held), the free nodes numbered in a
// fill-reducing order: approximate minimum degree on the graph of the nodes,
// a ninth of H's scalar pattern, which keeps each node's three unknowns
// together and leaves the factorisation no ordering of its own to find.
std::vector<int> unknown_columns(const std::vector<PoseGraphEdge>& edges,
                                 const std::vector<unsigned char>& held, int& unknowns) {
  std::vector<int> index(held.size(), -1);  // among the free nodes
  std::vector<int> free_nodes;
  for (size_t i = 0; i < held.size(); ++i)
    if (!held[i]) {
      index[i] = static_cast<int>(free_nodes.size());
      free_nodes.push_back(static_cast<int>(i));
    }
  const int n = static_cast<int>(free_nodes.size());
  unknowns = 3 * n;
  std::vector<int> column(held.size(), -1);
  if (n == 0) return column;
  std::vector<Eigen::Triplet<double>> links;
  for (int k = 0; k < n; ++k) links.emplace_back(k, k, 1.0);
  for (const PoseGraphEdge& edge : edges)
    if (index[edge.from] >= 0 && index[edge.to] >= 0)
      links.emplace_back(index[edge.from], index[edge.to], 1.0);
  Eigen::SparseMatrix<double> pattern(n, n);
  pattern.setFromTriplets(links.begin(), links.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int>()(pattern, order);  // order.indices()[k]: the k-th to eliminate
  for (int k = 0; k < n; ++k) column[static_cast<size_t>(free_nodes[static_cast<size_t>(order.indices()[k])])] = 3 * k;
  return column;
}

std::vector<Pose2> apply_step(const std::vector<Pose2>& poses, const std::vector<int>& column,
                              const Eigen::VectorXd& step) {
  std::vector<Pose2> moved = poses;
  for (size_t i = 0; i < moved.size(); ++i) {
    const int c = column[i];
    if (c < 0) continue;
    moved[i].x += step[c];
    moved[i].y += step[c + 1];
    moved[i].theta = normalize_angle(moved[i].theta + step[c + 2]);
  }
  return moved;
}

}  // namespace

int PoseGraph::add_node(const Pose2& initial) {
  if (!finite(initial)) throw std::invalid_argument("PoseGraph::add_node: non-finite pose");
  poses_.push_back({initial.x, initial.y, normalize_angle(initial.theta)});
  fixed_.push_back(poses_.size() == 1 ? 1 : 0);
  return static_cast<int>(poses_.size()) - 1;
}

int PoseGraph::add_edge(const PoseGraphEdge& edge) {
  const int n = static_cast<int>(poses_.size());
  if (edge.from < 0 || edge.from >= n || edge.to < 0 || edge.to >= n)
    throw std::invalid_argument("PoseGraph::add_edge: node index out of range");
  if (edge.from == edge.to) throw std::invalid_argument("PoseGraph::add_edge: from == to");
  if (!finite(edge.measurement))
    throw std::invalid_argument("PoseGraph::add_edge: non-finite measurement");
  const Eigen::Matrix3d& m = edge.information;
  if (!m.allFinite()) throw std::invalid_argument("PoseGraph::add_edge: non-finite information");
  const double scale = m.cwiseAbs().maxCoeff();
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw std::invalid_argument("PoseGraph::add_edge: information not symmetric");
  const Eigen::Matrix3d symmetric = 0.5 * (m + m.transpose());
  const Eigen::Vector3d eig =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(symmetric, Eigen::EigenvaluesOnly).eigenvalues();
  if (eig.minCoeff() < -1e-9 * eig.cwiseAbs().maxCoeff())
    throw std::invalid_argument("PoseGraph::add_edge: information not positive semidefinite");
  PoseGraphEdge stored = edge;
  stored.measurement.theta = normalize_angle(edge.measurement.theta);
  stored.information = symmetric;
  edges_.push_back(stored);
  return static_cast<int>(edges_.size()) - 1;
}

void PoseGraph::set_fixed(int node, bool fixed) {
  if (node < 0 || node >= static_cast<int>(poses_.size()))
    throw std::out_of_range("PoseGraph::set_fixed: node index out of range");
  fixed_[static_cast<size_t>(node)] = fixed ? 1 : 0;
}

bool PoseGraph::is_fixed(int node) const {
  if (node < 0 || node >= static_cast<int>(poses_.size()))
    throw std::out_of_range("PoseGraph::is_fixed: node index out of range");
  return fixed_[static_cast<size_t>(node)] != 0;
}

double PoseGraph::edge_chi2(int edge) const {
  if (edge < 0 || edge >= static_cast<int>(edges_.size()))
    throw std::out_of_range("PoseGraph::edge_chi2: edge index out of range");
  const PoseGraphEdge& e = edges_[static_cast<size_t>(edge)];
  return mahalanobis2(e, edge_error(e, poses_[e.from], poses_[e.to]));
}

size_t PoseGraph::memory_bytes() const {
  return poses_.capacity() * sizeof(Pose2) + fixed_.capacity() * sizeof(unsigned char) +
         edges_.capacity() * sizeof(PoseGraphEdge);
}

PoseGraphResult PoseGraph::optimise(const PoseGraphOptions& options) {
  if (!(options.huber_delta > 0.0))
    throw std::invalid_argument("PoseGraph::optimise: huber_delta must be > 0");
  const double delta = options.huber_delta;

  PoseGraphResult result;
  double chi2 = total_chi2(edges_, poses_, delta);
  result.initial_chi2 = result.final_chi2 = chi2;
  int unknowns = 0;
  const std::vector<int> column = unknown_columns(edges_, held_nodes(), unknowns);
  if (edges_.empty() || unknowns == 0 || chi2 == 0.0) {
    result.converged = true;
    return result;
  }

  const std::vector<Pose2> start = poses_;
  NormalEquations eq(unknowns);
  // The columns are already in a fill-reducing order.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> solver;
  double lambda = 0.0, lambda_min = 0.0, lambda_max = 0.0;

  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    linearise(edges_, poses_, column, delta, eq);
    result.iterations = iteration + 1;
    if (iteration == 0) {
      solver.analyzePattern(eq.h);
      double scale = 0.0;
      for (int k = 0; k < unknowns; ++k)
        scale = std::max(scale, std::fabs(eq.h.valuePtr()[eq.diagonal_slot(k)]));
      if (!(scale > 0.0)) {  // only zero information reaches the free nodes
        result.converged = true;
        return result;
      }
      lambda = kInitialDamping * scale;
      lambda_min = kMinDamping * scale;
      lambda_max = kMaxDamping * scale;
    }

    bool accepted = false, stationary = false, solved = false;
    double nu = 2.0;
    for (int retry = 0; retry < kMaxRetries && !accepted && !stationary; ++retry) {
      Eigen::SparseMatrix<double> damped = eq.h;
      for (int k = 0; k < unknowns; ++k) damped.valuePtr()[eq.diagonal_slot(k)] += lambda;
      solver.factorize(damped);
      Eigen::VectorXd step;
      if (solver.info() == Eigen::Success) step = solver.solve(-eq.b);
      double moved_chi2 = chi2;
      std::vector<Pose2> moved;
      if (solver.info() == Eigen::Success && step.allFinite()) {
        solved = true;
        if (step.lpNorm<Eigen::Infinity>() < kNegligibleStep) {
          stationary = true;
          break;
        }
        moved = apply_step(poses_, column, step);
        moved_chi2 = total_chi2(edges_, moved, delta);
      }
      if (moved_chi2 < chi2) {
        // Gain ratio: the actual decrease over that of the quadratic model
        // chi2 + 2bᵀΔ + ΔᵀHΔ, which is Δᵀ(λΔ - b) for the damped step; λ
        // falls by up to 3x when the model is good (Nielsen's rule).
        const double predicted = step.dot(lambda * step - eq.b);
        const double gain = predicted > 0.0 ? (chi2 - moved_chi2) / predicted : 1.0;
        const double t = 2.0 * gain - 1.0;
        lambda = std::max(lambda_min, lambda * std::max(1.0 / 3.0, 1.0 - t * t * t));
        const double relative_decrease = (chi2 - moved_chi2) / chi2;
        poses_ = std::move(moved);
        chi2 = moved_chi2;
        accepted = true;
        if (chi2 == 0.0 || relative_decrease < options.min_relative_decrease) stationary = true;
      } else {  // worse, or no usable solution: damp harder (closer to a short gradient step)
        lambda = std::min(lambda_max, lambda * nu);
        nu *= 2.0;
      }
    }
    if (!solved && !accepted) {  // not one damped system could be solved
      poses_ = start;
      result.final_chi2 = result.initial_chi2;
      result.converged = false;
      return result;
    }
    // No damped step lowers chi2: with λ this large the step is a short
    // gradient step, so the poses sit at a minimum up to rounding.
    if (stationary || !accepted) {
      result.converged = true;
      break;
    }
  }
  result.final_chi2 = chi2;
  return result;
}

std::vector<unsigned char> PoseGraph::held_nodes() const {
  // Union–find over the edges that carry information, each root the lowest
  // index of its part, so the choice of anchor is deterministic.
  std::vector<int> root(poses_.size());
  for (size_t i = 0; i < root.size(); ++i) root[i] = static_cast<int>(i);
  const auto find = [&root](int i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  for (const PoseGraphEdge& edge : edges_) {
    if (edge.information.isZero(0.0)) continue;
    const int a = find(edge.from), c = find(edge.to);
    if (a < c) root[c] = a;
    else root[a] = c;
  }
  std::vector<unsigned char> anchored(poses_.size(), 0);
  for (size_t i = 0; i < poses_.size(); ++i)
    if (fixed_[i]) anchored[find(static_cast<int>(i))] = 1;
  std::vector<unsigned char> held(fixed_);
  for (size_t i = 0; i < poses_.size(); ++i)
    if (find(static_cast<int>(i)) == static_cast<int>(i) && !anchored[i]) held[i] = 1;
  return held;
}

}  // namespace rbpf
