#include "core/resampler.h"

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
  for (double x : w) total += x;
  const double step = total / count;
  double target = u0 * step;
  double cumulative = 0.0;
  for (size_t i = 0; i < w.size() && static_cast<int>(out.size()) < count; ++i) {
    cumulative += w[i];
    while (cumulative > target && static_cast<int>(out.size()) < count) {
      out.push_back(static_cast<int>(i));
      target += step;
    }
  }
  // Rounding can leave the last target a hair above the total: give it the last particle.
  while (static_cast<int>(out.size()) < count) out.push_back(static_cast<int>(w.size() - 1));
  return out;
}

}  // namespace rbpf
