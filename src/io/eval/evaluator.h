// The relative-pose metric of Kümmerle et al., "On Measuring the Accuracy of
// SLAM Algorithms" (Autonomous Robots 27, 2009).
//
// For each relation (t1, t2, δ*): take the trajectory poses nearest in time to
// t1 and t2, δ = x(t1)⁻¹ ⊕ x(t2); translational error = |δ.xy - δ*.xy|,
// rotational error = |normalize(δ.θ - δ*.θ)|. Reported as mean ± sample
// standard deviation of the error and of its square. A relation whose nearest
// pose is further than max_time_offset_s from t1 or t2 is not matched.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "io/eval/relations.h"
#include "io/trajectory_io.h"

namespace rbpf {

struct ErrorStat {
  double mean = 0.0;
  double stddev = 0.0;  // sample standard deviation (n - 1)
};

struct EvaluationOptions {
  double max_time_offset_s = 0.5;
};

struct EvaluationResult {
  size_t relations = 0;  // relations given
  size_t matched = 0;    // relations scored
  ErrorStat trans_m;        // |Δ translation| [m]
  ErrorStat trans_sq_m2;    // |Δ translation|² [m²]
  ErrorStat rot_rad;        // |Δ yaw| [rad]
  ErrorStat rot_sq_rad2;    // |Δ yaw|² [rad²]
  ErrorStat rot_deg;        // |Δ yaw| [deg]
};

EvaluationResult evaluate_relations(const std::vector<TimedPose>& trajectory,
                                    const std::vector<Relation>& relations,
                                    const EvaluationOptions& options = {});

}  // namespace rbpf
