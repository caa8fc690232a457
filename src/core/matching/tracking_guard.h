// TrackingGuard: a local correlative search for a particle whose hill climb
// is lost (the "local guard", docs/design/guard.md; Cartographer's real-time
// correlative scan matcher plays this part in Hess et al. 2016).
//
// The filter's climb (ScanMatcher::match) reaches about ±0.1 m and ±0.1 rad
// from where it starts; wheel odometry that under-reports a fast turn (slip,
// skid steering) can leave the motion sample outside that basin, and the
// climb then stops on a poor optimum and the map bends. The guard:
//   due:     at an update, the best climb's score per matched beam is below
//            guard_score_ratio x the typical one (a running mean of the
//            heaviest particle's over past updates), or the odometry turned at
//            guard_turn_rate_rad_s or faster since the last update (off by
//            default). One particle's climb failing is a motion sample in the
//            tail, which its weight takes care of; the best one failing is
//            the odometry having left every particle outside the basin;
//   search:  for every particle, every pose of the window ±guard_linear_m, ±guard_angular_rad
//            around the particle's odometry prediction, scored by
//            CorrelativeMatcher against the particle's own map near the robot,
//            then climbed by the filter's matcher;
//   adopt:   only where the search found a pose for some particle that
//            scores more than (1 + guard_min_gain) times the best climb (else
//            the scan itself was poor: people, glass, an open hall), and then
//            for each particle whose search beats its own climb by that gain.
//            A climb that was right is never moved.
// Pure and deterministic: search() reads its arguments only and may run for
// several particles at once; observe() is called once per update, serially.
// A search's correlation grid is transient (about 2 MB per thread at 5 cm
// cells and guard_max_range_m = 15 m), like the loop closer's.
#pragma once

#include "core/map/grid_map.h"
#include "core/common/pose.h"
#include "core/matching/scan_matcher.h"
#include "core/map/scan_points.h"
#include "core/matching/typical_score.h"

namespace rbpf {

// The guard's parameters, the only copy of their defaults. It searches when
// the best climb scores below guard_score_ratio x the typical score per beam,
// or the odometry turned at guard_turn_rate_rad_s or faster (0: never for that
// alone: it moved tail particles on good scans); the filter is lost when the
// best search beats the best climb by guard_min_gain, and then a particle
// takes its search's pose if it beats its own climb by as much. A lost
// filter's search beats its climbs several times over, a poor scan's by a few
// percent (docs/design/guard.md).
struct TrackingGuardOptions {
  bool tracking_guard = true;
  double guard_score_ratio = 0.5;
  double guard_turn_rate_rad_s = 0.0;
  // The window: +- this in x and y around the odometry prediction, +- this in
  // theta. Odometry that under-reports a turn does not trigger the angular
  // update, so a whole slip can land in one update.
  double guard_linear_m = 0.5;
  double guard_angular_rad = 1.0;   // 57 deg
  double guard_max_range_m = 15.0;  // scan points beyond are not searched
  double guard_min_gain = 0.5;
};

class TrackingGuard {
 public:
  TrackingGuard(const TrackingGuardOptions& options, const SensorOptions& sensor, const MapOptions& map);

  bool enabled() const { return enabled_; }

  // The score per matched beam of a climb that ended at `score` on `scan`.
  static double score_fraction(double score, const ScanPoints& scan);

  // Whether an update whose best climb scored `score_fraction` warrants a
  // search, the odometry having turned at `turn_rate_rad_s` since the last
  // update. Never by the score before a typical one exists (the first update).
  bool due(double score_fraction, double turn_rate_rad_s) const;

  // The search from `prediction`, climbed by `matcher`: the pose it found and
  // its score (score 0 where nothing was found).
  MatchResult search(const ScanMatcher& matcher, const GridMap& map, const Pose2& prediction,
                     const ScanPoints& scan) const;

  // Whether `search_score` beats `climb_score` by the gain: for the update's
  // best search against its best climb, whether the filter is lost; then for
  // each particle, whether it takes its search's pose over its climb's.
  bool beats(double climb_score, double search_score) const;

  // After an update: the best particle's score fraction joins the typical one
  // (TypicalScore: an exponential mean over about the last 20 updates).
  void observe(double best_score_fraction) { typical_.observe(best_score_fraction); }
  double typical_score_fraction() const { return typical_.value(); }

 private:
  bool enabled_;
  double score_ratio_, turn_rate_rad_s_, linear_m_, angular_rad_, range_m_, min_gain_;
  double resolution_m_;
  TypicalScore typical_;
};

}  // namespace rbpf
