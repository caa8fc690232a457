#include "core/filter/resampler.h"

#include <algorithm>
#include <cmath>

namespace rbpf {

std::vector<double> normalize_log_weights(const std::vector<double>& log_weights, double gain) {
  std::vector<double> w(log_weights.size());
  if (w.empty()) return w;
  const double lmax = *std::max_element(log_weights.begin(), log_weights.end());
  double sum = 0.0;
  for (size_t i = 0; i < w.size(); ++i) sum += w[i] = std::exp(gain * (log_weights[i] - lmax));
  for (double& x : w) x /= sum;  // sum >= 1: the maximum contributes exp(0)
  return w;
}

double effective_sample_size(const std::vector<double>& w) {
  double sq = 0.0;
  for (double x : w) sq += x * x;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

std::vector<int> low_variance_resample(const std::vector<double>& w, int count, double u0) {
  std::vector<int> out;
  if (w.empty() || count <= 0) return out;
  out.reserve(static_cast<size_t>(count));
  double total = 0.0;
  int last_positive = -1;
  for (size_t i = 0; i < w.size(); ++i) {
    total += w[i];
    if (w[i] > 0.0) last_positive = static_cast<int>(i);
  }
  if (last_positive < 0) last_positive = static_cast<int>(w.size()) - 1;  // all zero: keep order
  const double step = total / count;
  double cumulative = 0.0;
  size_t i = 0;
  for (int k = 0; k < count; ++k) {
    const double target = (u0 + k) * step;  // not accumulated: no drift past the total
    while (i < w.size() && cumulative + w[i] <= target) cumulative += w[i++];
    // Rounding can still put the last target at the total: it belongs to the
    // last particle that has weight.
    out.push_back(i < w.size() ? static_cast<int>(i) : last_positive);
  }
  return out;
}

}  // namespace rbpf
