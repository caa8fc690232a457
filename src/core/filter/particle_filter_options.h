// ParticleFilterOptions: the filter's own parameters (particles, update
// policy, weights, resampling) with GMapping's ROS defaults, the only copy of
// them, and the options of the parts it composes.
//
// The parts' options are bases, not members, so that every parameter has one
// name: the member's name is the key of the config file and of --set
// (core/slam_config.h). A part takes its own options:
// ScanMatcher(config) passes the ScanMatcherOptions of a ParticleFilterOptions.
#pragma once

#include <cstdint>

#include "core/filter/motion_noise.h"
#include "core/filter/proposal_options.h"
#include "core/map/map_options.h"
#include "core/map/scan_points.h"
#include "core/matching/scan_matcher_options.h"
#include "core/matching/tracking_guard.h"

namespace rbpf {

struct ParticleFilterOptions : SensorOptions,
                               MapOptions,
                               MotionNoise,
                               ScanMatcherOptions,
                               ProposalOptions,
                               TrackingGuardOptions {
  // --- particles and threads -------------------------------------------------
  int particles = 30;                // N
  int threads = 0;                   // 0: all cores
  uint64_t seed = 0;                 // run seed; every random draw derives from it
  uint64_t memory_budget_bytes = 0;  // 0: none; else N is capped to fit (ParticleBudget)

  // --- update policy (GMapping's processScan) ---------------------------------
  double linear_update_m = 1.0;
  double angular_update_rad = 0.5;
  double temporal_update_s = -1.0;   // < 0: off
  double max_odometry_jump_m = 5.0;  // a larger step between scans is a discontinuity

  // true: draw motion noise at every scan (GMapping); false: once per update,
  // for the whole odometry increment since the last one (the paper's u_{t-1}).
  bool sample_every_scan = true;

  // --- matching and weights ---------------------------------------------------
  double ogain = 3.0;          // likelihood smoothing: w = exp(l / (ogain * ogain_particles))
  // The particle count the smoothing divides by. GMapping divides by the
  // current count N (0 here): more particles then flatten every weight, the
  // filter resamples less and keeps lineages whose maps disagree, and the
  // best particle (the highest path likelihood) hops between them. A fixed
  // count makes the weights a function of the likelihoods alone, whatever N
  // (docs/design/filter.md, "Weights").
  int ogain_particles = 30;
  double minimum_score = 0.0;  // below: keep the odometry pose
  // Also climb from the particle's odometry prediction x_{t-1} (+) u_t (its
  // pose at its last update moved by the odometry since, without the sampled
  // noise) and keep the higher score (ScanMatcher::match_best_of): twice the
  // matching time (docs/design/filter.md, "Scan-matched proposal").
  bool match_from_odometry = false;

  // --- resampling --------------------------------------------------------------
  double resample_threshold = 0.5;  // resample when Neff < threshold * N
};

}  // namespace rbpf
