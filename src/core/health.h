// Run health: whether a run's map can be trusted, from the counters the
// filter and the back-end keep (docs/design/health.md). A pure function of
// those counters: it reads them and changes nothing, so a run's trajectory and
// map are the same with or without it.
//
// The verdict is the worst of its checks; each check is a share of events,
// with the level at which it makes the run "degraded" (look at the map before
// trusting it) and, for those that can tell it alone, "lost" (the map is
// almost certainly broken: two copies of a corridor, a bent loop). A check
// fires only from kMinEvents events on: one or two odd updates happen in any
// long run (a crowd in front of the laser, a glass wall), three at a share
// that high are a pattern. A check whose whole is 0 (no loop closure reached
// the graph, no tracker) is not judged.
//
// The checks and why their levels sit where they do:
//   low_score   updates whose best match scored below half the typical score
//               per matched beam (FilterStats::low_score_updates). When the
//               filter tracks, that happens where most of the scan sees what
//               the map does not hold yet, the first update or so through a
//               door into an unmapped room or hall: a few updates per new
//               place, and places are tens of updates apart at the update
//               policy's metre and half radian. Degraded at 1 update in 20,
//               which a run only reaches if something beyond new places keeps
//               the matches down. Lost at 1 in 5: when the filter loses track
//               for good its matches stay low until the typical score (a mean
//               over about 20 updates) follows them down, a dozen updates per
//               loss, so 1 in 5 is a loss every few dozen updates.
//   guard_lost  updates where the tracking guard found every particle's climb
//               lost and its search beat them by guard_min_gain
//               (FilterStats::guard_lost): the odometry left the particles
//               outside the matcher's reach. The guard repairs most of them,
//               but each is a moment the map could have bent. A clean run has
//               none or one; degraded at 1 update in 100, lost at 1 in 20
//               (the odometry is then wrong about as often as the map is
//               updated: latency, slip, under-reported turns).
//   unmatched   particle updates whose match found nothing (score <=
//               minimum_score, FilterStats::unmatched): a particle whose pose
//               is off its own map entirely. The proposal draws particles a
//               few centimetres around the match, so a tracking filter has
//               essentially none; degraded at 1 in 100 particle updates, lost
//               at 1 in 10 (a tenth of the particle set off its map).
//   loop_inconsistent  loop closures taken into the pose graph and later
//               pruned as inconsistent with the others and the path
//               (LoopStats::rejected_inconsistent of added_to_graph). The
//               search's score, uniqueness and confirmation gates let few
//               false matches through, so pruning is rare where the path is
//               right; where it is pruning often, the path between closures
//               is wrong (the closures are right and contradict it) or the
//               place repeats. Degraded at 1 in 4, lost at 1 in 2: then the
//               back-end cannot tell which half of its evidence to believe.
//   no_motion   a run of kNoMotionMinScans scans or more whose odometry never
//               crossed the update thresholds: one update, the map the first
//               scan alone (count: every scan of such a run, else 0). A robot
//               left standing for a whole run is rare; odometry that is
//               missing or stuck (a log without it, a driver that froze) is
//               not, and the map then says nothing of where the robot went.
//               Degraded only: the robot may really have stood still.
//   tracker     scans whose per-scan laser tracker corrected the odometry by
//               more than its threshold, of the scans it tracked
//               (HealthInputs::tracker_*). Odometry that the laser corrects on
//               1 scan in 10 is not odometry the filter's motion model
//               describes; the tracker repairs it, so this check only
//               degrades: it points at the odometry, not at the map.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/backend/loop_closer.h"
#include "core/filter/particle_filter.h"

namespace rbpf {

enum class HealthVerdict { kOk = 0, kDegraded = 1, kLost = 2 };
// "ok", "degraded", "lost".
const char* health_verdict_name(HealthVerdict verdict);

// The counters the verdict reads.
struct HealthInputs {
  // The filter (FilterStats).
  size_t scans = 0;
  size_t updates = 0;
  size_t low_score_updates = 0;
  size_t guard_lost = 0;
  size_t particle_updates = 0;
  size_t unmatched = 0;
  // The back-end (LoopStats).
  size_t loop_added_to_graph = 0;
  size_t loop_rejected_inconsistent = 0;
  // A per-scan tracker's disagreements with the odometry: the scans it
  // tracked, and those whose laser correction exceeded its threshold. Both 0
  // (no tracker): not judged.
  size_t tracker_scans = 0;
  size_t tracker_corrections = 0;
};

// The inputs from a run's counters (the tracker's left at 0).
HealthInputs health_inputs(const FilterStats& filter, const LoopStats& loop);

// The levels of the checks (the header comment says why).
struct HealthLimits {
  static constexpr size_t kMinEvents = 3;
  static constexpr double kLowScoreDegraded = 0.05, kLowScoreLost = 0.20;
  static constexpr double kGuardLostDegraded = 0.01, kGuardLostLost = 0.05;
  static constexpr double kUnmatchedDegraded = 0.01, kUnmatchedLost = 0.10;
  static constexpr double kLoopInconsistentDegraded = 0.25, kLoopInconsistentLost = 0.50;
  static constexpr size_t kNoMotionMinScans = 100;
  static constexpr double kTrackerDegraded = 0.10;  // never lost by this check alone
};

struct HealthCheck {
  std::string name;    // low_score, guard_lost, unmatched, loop_inconsistent, no_motion, tracker
  size_t count = 0;    // events
  size_t total = 0;    // what they are a share of (0: not judged)
  double share = 0.0;  // count / total, 0 when total is 0
  double degraded_at = 0.0;  // share at which the check degrades the run
  double lost_at = 0.0;      // ... and calls it lost; 0: never by this check
  HealthVerdict level = HealthVerdict::kOk;
  std::string reason;  // what it means and what to do; empty when ok
};

struct HealthReport {
  HealthVerdict verdict = HealthVerdict::kOk;
  std::vector<HealthCheck> checks;   // every check, in the order above
  std::vector<std::string> reasons;  // the reasons of the checks not ok, worst first
};

HealthReport assess_health(const HealthInputs& inputs);

}  // namespace rbpf
