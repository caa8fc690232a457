// SlamConfig: every parameter of the filter, with GMapping's ROS defaults.
//
// One struct, defaults in-class; those of the motion noise, the scan matcher
// and the proposal's grid are taken from their modules' parameter structs
// (motion_noise.h, scan_matcher_params.h, proposal_params.h), which hold the
// only copy. Sources override it in one direction only:
// defaults <- config file <- board profile <- command line. validate() is
// called once, before the filter is built; the filter trusts it afterwards.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/filter/motion_noise.h"
#include "core/filter/proposal_params.h"
#include "core/matching/scan_matcher_params.h"

namespace rbpf {

struct SlamConfig {
  // --- particles and threads -------------------------------------------------
  int particles = 30;                  // N
  int threads = 0;                     // 0: all cores
  uint64_t seed = 0;                   // run seed; every random draw derives from it
  uint64_t memory_budget_bytes = 0;    // 0: none; else N is capped to fit (ParticleBudget)

  // --- sensor ------------------------------------------------------------------
  double max_range_m = 50.0;     // readings >= this are "no return"
  double usable_range_m = 80.0;  // readings beyond are not matched (maxUrange); clipped to max range
  double min_range_m = 0.0;      // readings <= this are invalid
  // A no-return (>= max_range_m) clears free space in the output map up to
  // this range only (0: never; the particle maps never see it): cleared to
  // the max range, no-returns through doors and windows spray free space far
  // outside the building (docs/MAPS.md). A reading beyond
  // usable_range_m but below the max range is a real return and clears up to
  // usable_range_m.
  double no_return_free_range_m = 5.0;

  // --- update policy (GMapping's processScan) -----------------------------------
  double linear_update_m = 1.0;
  double angular_update_rad = 0.5;
  double temporal_update_s = -1.0;  // < 0: off
  double max_odometry_jump_m = 5.0; // a larger step between scans is a discontinuity

  // --- odometry motion model p(x_t | x_{t-1}, u_t) -----------------------------
  double srr = MotionNoise{}.srr;  // translation noise from translation
  double srt = MotionNoise{}.srt;  // rotation noise from translation
  double str = MotionNoise{}.str;  // translation noise from rotation
  double stt = MotionNoise{}.stt;  // rotation noise from rotation
  // true: draw motion noise at every scan (GMapping); false: once per update,
  // for the whole odometry increment since the last one (the paper's u_{t-1}).
  bool sample_every_scan = true;

  // --- scan matcher (the proposal's mode search) ---------------------------------
  double sigma = ScanMatcherParams{}.sigma;  // endpoint match: score += exp(-d^2 / sigma)
  int kernel_size = ScanMatcherParams{}.kernel_size;  // search window around each endpoint, in cells
  double lstep_m = ScanMatcherParams{}.lstep_m;  // initial linear step of the hill climber
  double astep_rad = ScanMatcherParams{}.astep_rad;  // initial angular step
  int iterations = ScanMatcherParams{}.iterations;  // step halvings
  double lsigma = ScanMatcherParams{}.lsigma;  // beam likelihood: log p(z|x) += -d^2 / lsigma
  double ogain = 3.0;           // likelihood smoothing: w = exp(l / (ogain * N))
  int lskip = 0;                // use every (lskip+1)-th beam
  double minimum_score = 0.0;   // below: keep the odometry pose
  bool free_cell_check = ScanMatcherParams{}.free_cell_check;  // match only cells with free space in front (see ScanMatcher)
  // Also climb from the particle's odometry prediction x_{t-1} ⊕ u_t (its pose
  // at its last update moved by the odometry since, without the sampled noise)
  // and keep the higher score (ScanMatcher::match_best_of). Twice the matching
  // time (docs/design/filter.md, "Scan-matched proposal").
  bool match_from_odometry = false;

  // --- improved proposal: sample around the mode, draw from N(μ, Σ) ------------
  bool improved_proposal = false;
  double llsamplerange = ProposalParams{}.linear_range_m;  // ± linear sampling range [m]
  double llsamplestep = ProposalParams{}.linear_step_m;  // linear sampling step [m]
  double lasamplerange = ProposalParams{}.angular_range_rad;  // ± angular sampling range [rad]
  double lasamplestep = ProposalParams{}.angular_step_rad;  // angular sampling step [rad]

  // --- resampling ------------------------------------------------------------------
  double resample_threshold = 0.5;  // resample when Neff < threshold * N

  // --- map --------------------------------------------------------------------------
  double delta_m = 0.05;            // cell size
  double occupied_threshold = 0.25; // output map: hits/visits above is occupied

  // --- local guard (TrackingGuard: a correlative search where the climb is lost) ----
  // Searched when the best climb scores below guard_score_ratio x the typical
  // score per beam, or the odometry turned at guard_turn_rate_rad_s or faster
  // (0: never for that alone: it moves tail particles where nothing was
  // lost, docs/design/guard.md); the filter is lost when the
  // best search beats the best climb by guard_min_gain, and then a particle
  // takes its search's pose if it beats its own climb by as much.
  bool tracking_guard = true;
  double guard_score_ratio = 0.5;
  double guard_turn_rate_rad_s = 0.0;
  // The window: ± this in x and y around the odometry prediction, ± this in θ.
  // Odometry that under-reports a turn does not trigger the angular update, so
  // a whole slip can land in one update (docs/design/guard.md).
  double guard_linear_m = 0.5;
  double guard_angular_rad = 1.0;     // 57 deg
  double guard_max_range_m = 15.0;    // scan points beyond are not searched
  // A lost filter's search beats its climbs several times over; a poor scan's
  // by a little (docs/design/guard.md).
  double guard_min_gain = 0.5;

  // --- loop closure (LoopCloser: the back-end beside the filter) -------------------
  // At an update, the best particle's earlier nodes at least loop_min_travel_m of
  // travel back whose poses lie within the search window of the current pose
  // (half-width loop_window_base_m + loop_window_per_m x the travel since them,
  // at most loop_max_window_m; the same for the angle) are searched for the
  // scans of the last loop_query_travel_m, with CorrelativeMatcher.
  bool loop_closure = true;
  double loop_min_travel_m = 30.0;
  double loop_window_base_m = 1.0;
  double loop_window_per_m = 0.03;      // the drift a path can gather: 3% of travel
  double loop_max_window_m = 15.0;
  double loop_angle_base_rad = 0.1;
  double loop_angle_per_m = 0.0005;     // ~0.03 deg per metre driven
  double loop_max_angle_rad = 0.35;     // 20 deg
  double loop_query_travel_m = 10.0;    // the query: scans of the last this many metres
  double loop_search_every_m = 5.0;     // travel between two searches
  int loop_max_reference_nodes = 150;   // the nearest candidates make the reference
  double loop_resolution_m = 0.1;       // correlation grid cell and search step
  double loop_blur_m = 0.1;             // σ of the grid's blur
  double loop_min_score = 0.55;         // CorrelativeMatcher's score in [0, 1]
  double loop_uniqueness_ratio = 0.9;   // a rival within this ratio of the best: ambiguous
  double loop_exclusion_m = 1.0;        // a rival lies more than this from the best
  uint64_t loop_max_evaluations = 60'000'000;  // point lookups per search: its time bound
  double loop_sigma_m = 0.05;           // a closure edge's std, translation
  double loop_sigma_rad = 0.01;         // and rotation
  double loop_max_residual = 3.0;       // after optimising, a closure whose Mahalanobis error exceeds this is dropped
  // The graph's edges between consecutive updates: std of the filter's relative
  // pose, a floor plus a share of the step (its drift).
  double chain_sigma_m = 0.01;
  double chain_sigma_per_m = 0.02;
  double chain_sigma_rad = 0.002;
  double chain_sigma_rad_per_m = 0.002;
  // Below these the filter's own matcher holds the map (they lie beyond its
  // basin), and a rebuild from closures at the level of their own error only
  // perturbs it; beyond them the path has drifted out of reach
  // (docs/design/back-end.md, "Pose graph and pruning").
  double loop_min_correction_m = 0.25;  // the map is rebuilt when the current pose moves more
  double loop_min_correction_rad = 0.05;
  // A correction beyond those is taken when the next search agrees to within:
  double loop_confirm_m = 0.3;
  double loop_confirm_rad = 0.03;

  // --- path refinement (path_refinement.h: at the end of the run) ----------------
  // Rounds of matching every update's scan against the finished map, the map
  // rebuilt after each (0: off); each round gains less than the one before
  // (docs/design/refinement.md; the cost per run: docs/BENCHMARKS.md).
  int refine_rounds = 10;

  // Returns one message per bad value ("particles must be >= 1, got 0"); empty if valid.
  std::vector<std::string> validate() const;
};

// Names of the presets apply_preset() knows: "gmapping".
std::vector<std::string> preset_names();
// Sets the fields a preset fixes and leaves the rest. "gmapping": GMapping's
// ROS defaults for every parameter it has (the motion noise, matcher,
// likelihood, update policy, resampling and map cell), and no loop closure:
// the filter as GMapping runs it, for comparisons one flag away. Throws
// std::invalid_argument naming the known presets for another name.
void apply_preset(const std::string& name, SlamConfig& config);

}  // namespace rbpf
