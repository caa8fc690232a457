// ParticleFilter: the Rao-Blackwellized particle filter of Grisetti,
// Stachniss and Burgard (2007), as GMapping runs it.
//
// For every scan:
//   1. motion     x_t^(i) ~ p(x_t | x_{t-1}^(i), u_t) for every particle;
// and when the robot has moved linear_update_m, turned angular_update_rad, or
// temporal_update_s has passed since the last update:
//   2. matching   move x_t^(i) to the scan-match mode of p(z_t | m^(i), x_t)
//                 (the improved proposal's mode);
//   3. weighting  w^(i) ∝ w^(i) p(z_t | m^(i), x_t^(i)), normalised,
//                 Neff = 1 / Σ w²;
//   4. resampling low-variance, only when Neff < resample_threshold N;
//   5. map update integrate z_t into every m^(i).
// Steps 1, 2, 5 and the map copies of step 4 run in parallel over particles.
// Every random draw comes from a RandomStream keyed by (seed, particle, scan),
// so the result does not depend on the number of threads.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "core/map/grid_map.h"
#include "core/common/laser_scan.h"
#include "core/map/map_image.h"
#include "core/filter/memory_account.h"
#include "core/common/memory_counter.h"
#include "core/filter/motion_model.h"
#include "core/filter/particle.h"
#include "core/filter/particle_budget.h"
#include "core/filter/proposal.h"
#include "core/matching/scan_matcher.h"
#include "core/filter/particle_filter_options.h"
#include "core/trajectory/trajectory_interpolation.h"
#include "core/matching/tracking_guard.h"
#include "core/matching/typical_score.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {


// Wall-clock seconds spent in each step, summed over the run.
struct PhaseTimes {
  double motion_s = 0.0;
  double matching_s = 0.0;   // scan matching and the likelihood
  double weighting_s = 0.0;  // normalisation, Neff, tree nodes
  double resampling_s = 0.0;
  double map_update_s = 0.0;
  double rebase_s = 0.0;     // rebuilding the map after loop closures (rebase)
};

// A change of the particle count made by the memory budget.
struct ParticleCountChange {
  int update = 0;
  int from = 0;
  int to = 0;
  size_t held_bytes = 0;  // filter memory when the change was decided
};

// The filter's memory at an update, for memory-over-time reports.
struct MemorySample {
  int update = 0;
  int particles = 0;
  size_t filter_bytes = 0;      // all of FilterMemory
  size_t map_bytes = 0;         // tiles and their indices
  size_t trajectory_bytes = 0;  // trajectory nodes and their scans
  double map_area_m2 = 0.0;     // area of the tiles the best particle's map holds
};

struct FilterStats {
  size_t scans = 0;        // scans accepted by process()
  size_t rejected_invalid = 0;         // rejected by scan_input_problem(): dropped
  size_t beams_hit = 0;                // hit beams of the scans used at updates (the map's)
  size_t time_backwards = 0;           // earlier than the previous scan: processed anyway
  size_t odometry_jumps = 0;           // odometry moved > max_odometry_jump_m between scans
  size_t updates = 0;      // filter updates (the first scan included)
  size_t resamplings = 0;
  size_t rebases = 0;      // rebase() calls: loop-closure corrections and path-refinement rounds
  size_t unmatched = 0;    // particle updates where the score stayed <= minimum_score
  size_t particle_updates = 0;   // particles matched, summed over the updates (unmatched's whole)
  // Updates whose best match (the guard's search included) scored below
  // ParticleFilter::kLowScoreRatio x the typical score per matched beam
  // (TypicalScore, the same mean the guard uses), counted whether the guard is
  // on or not; scans with no beam to match are not counted.
  size_t low_score_updates = 0;
  size_t score_evaluations = 0;  // poses scored by the particles' climbs: the matching's cost, load-free
  size_t guard_searches = 0;         // updates where TrackingGuard searched
  size_t guard_lost = 0;             // ... and found the filter lost
  size_t guard_particles_moved = 0;  // particle updates that took the guard's pose
  double last_neff = 0.0;
  double total_update_s = 0.0;  // time in updates (steps 2-5 and the update's step 1)
  double max_update_s = 0.0;
  double last_update_s = 0.0;   // the latest update
  PhaseTimes phases;
  std::vector<ParticleCountChange> particle_changes;
  bool over_budget_with_one_particle = false;
  std::vector<MemorySample> memory_trace;  // every kMemoryTraceEvery updates
};


class ParticleFilter {
 public:
  // `config` must be valid (SlamConfig::validate() returned no error).
  explicit ParticleFilter(const ParticleFilterOptions& config);

  // Feeds one scan; returns true when it caused a filter update. A scan that
  // scan_input_problem() rejects (a non-finite time, pose or angle, or one
  // beyond its limits) is dropped and counted (stats()); one
  // older than the previous scan is counted and used. An odometry jump larger than
  // max_odometry_jump_m is taken as a discontinuity: counted, and the
  // particles are not moved by it. Beams are classified by make_scan_points:
  // a scan of only invalid readings leaves the particles at their prior.
  //
  // If it throws (std::bad_alloc: out of memory, with or without a budget),
  // the filter can still be read (trajectory, map, stats) but every later
  // process() throws std::logic_error. The scan is then either in no
  // particle's weight or path (the failure came before or during matching;
  // the poses carry its motion sample) or in every particle's path (it came
  // in resampling or the map update, after the match); trajectory_of() has
  // no pose for it either way.
  bool process(const LaserScan& input);
  // Whether a process() call threw (the filter is then read-only).
  bool failed() const { return failed_; }
  // Drops every particle but the best, releasing the tiles and nodes only the
  // others held: what a run that ran out of memory does before it renders the
  // best map. Unless it failed, the filter goes on with one particle.
  void keep_only_best() noexcept;

  // After a loop closure: `path_poses` are the optimised poses of the best
  // particle's path (one per update, root first, as lineage() orders it).
  // The best path's nodes take those poses, its map is rebuilt from them, and
  // every particle goes on from it: each shares the rebuilt map and the
  // corrected past, and its current pose is moved by the best's correction at
  // the current update (x' = x_new ⊕ x_old⁻¹ ⊕ x). Weights are kept.
  // Throws std::invalid_argument when the count does not match the path;
  // std::bad_alloc leaves the filter failed(), as process() does.
  void rebase(const std::vector<Pose2>& path_poses);

  // Bytes held beside the filter that count in its memory (and its budget)
  // from the next update on: the loop-closing back-end's (SlamPipeline).
  void set_back_end_bytes(size_t bytes) { back_end_bytes_ = bytes; }

  const std::vector<Particle>& particles() const { return particles_; }
  // The particles' normalised importance weights, as resampling sees them
  // (normalize_log_weights with weight_gain()); they sum to 1.
  std::vector<double> weights() const;
  // The gain applied to the log weights: 1 / (ogain ogain_particles), or
  // GMapping's 1 / (ogain N) with ogain_particles = 0 (N the current count).
  double weight_gain() const;
  // The particle with the highest lineage likelihood (GMapping's best particle).
  size_t best_index() const;
  // A particle's pose after the latest scan: its pose at its last update
  // moved by the odometry since, without the sampled noise.
  Pose2 current_pose(size_t particle) const { return odometry_prediction(particles_[particle]); }
  // The best particle's path: one node per update, root first (lineage());
  // empty without particles.
  std::vector<const TrajectoryNode*> best_path() const;
  // The best particle's path, one pose for every scan given so far: its pose
  // at each update, composed with odometry for the scans in between.
  std::vector<TimedPose> best_trajectory() const;
  // The same for any particle.
  std::vector<TimedPose> trajectory_of(size_t particle) const;
  // The best particle's map, ray-cast from its whole path.
  MapImage best_map() const;

  const FilterStats& stats() const { return stats_; }
  FilterMemory memory() const;
  // The counters the filter's maps and nodes are counted in (for maps made beside it).
  const MemoryAccount& memory_account() const { return memory_; }
  // Bytes the output map will need when rendered (kept free under a budget).
  size_t map_reserve_bytes() const;
  static constexpr int kMemoryTraceEvery = 25;
  // An update's best match below this share of the typical score is counted
  // in FilterStats::low_score_updates: at half, at least half the beams that
  // usually land on mapped walls did not (the robot entered unmapped space,
  // or no particle is where its map says); the guard's default trigger.
  static constexpr double kLowScoreRatio = 0.5;
  int threads() const { return threads_; }
  int requested_particles() const { return config_.particles; }

 private:
  bool process_scan(const LaserScan& input);
  bool update_due(const LaserScan& scan) const;
  void initialise(const std::shared_ptr<const LaserScan>& scan, const ScanPoints& points);
  void sample_motion(const Pose2& odom_from, const Pose2& odom_to);
  void match_and_weigh(const ScanPoints& points, double turn_rate_rad_s);
  // The particle's pose at its last update moved by the odometry since, without noise.
  Pose2 odometry_prediction(const Particle& p) const;
  MotionPrior motion_prior(const Particle& p) const;
  void resample_if_needed(const std::shared_ptr<const LaserScan>& scan);
  void integrate(const ScanPoints& points);
  void account_memory();

  ParticleFilterOptions config_;
  int threads_;
  // Declared before everything it counts, so it is destroyed last.
  MemoryAccount memory_;
  size_t back_end_bytes_ = 0;
  MotionModel motion_;
  ScanMatcher matcher_;
  TrackingGuard guard_;
  TypicalScore typical_score_;  // for low_score_updates: observed at every update
  ProposalOptions proposal_;
  ParticleBudget budget_;
  int target_particles_;
  std::vector<Particle> particles_;
  std::vector<ScanRecord> scans_;
  FilterStats stats_;

  bool initialised_ = false;
  bool failed_ = false;
  Pose2 last_odometry_;    // odometry of the previous scan
  Pose2 update_odometry_;  // odometry at the last update
  Pose2 odometry_correction_;  // continuous odometry = correction ⊕ raw odometry
  double linear_since_update_m_ = 0.0;
  double angular_since_update_rad_ = 0.0;
  double last_update_time_s_ = 0.0;
  int update_ = 0;
};

}  // namespace rbpf
