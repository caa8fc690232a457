// Importance weights and selective resampling (Grisetti et al. 2007).
//
// normalize_log_weights turns accumulated log-likelihoods l_i into normalised
// weights w_i ∝ exp(gain (l_i - max l)) (the filter's gain: 1 / (ogain
// ogain_particles), after GMapping's smoothing of an over-confident
// likelihood). Neff = 1 / Σ w_i², the effective sample size the paper
// resamples on (when Neff < N / 2).
// low_variance_resample draws `count` indices with one uniform offset u0 in
// [0, 1) (Thrun et al., Probabilistic Robotics, Table 4.4), so the result is a
// pure function of the weights and u0.
#pragma once

#include <vector>

namespace rbpf {

std::vector<double> normalize_log_weights(const std::vector<double>& log_weights, double gain);

double effective_sample_size(const std::vector<double>& normalized_weights);

// Indices in ascending order; index i appears about count * w_i times.
std::vector<int> low_variance_resample(const std::vector<double>& normalized_weights, int count,
                                       double u0);

}  // namespace rbpf
