#include "core/health.h"

#include <algorithm>
#include <cstdio>

namespace rbpf {
namespace {

HealthCheck judge(const char* name, size_t count, size_t total, double degraded_at, double lost_at) {
  HealthCheck c;
  c.name = name;
  c.count = count;
  c.total = total;
  c.share = total ? static_cast<double>(count) / static_cast<double>(total) : 0.0;
  c.degraded_at = degraded_at;
  c.lost_at = lost_at;
  if (total == 0 || count < HealthLimits::kMinEvents) return c;
  if (lost_at > 0.0 && c.share >= lost_at)
    c.level = HealthVerdict::kLost;
  else if (c.share >= degraded_at)
    c.level = HealthVerdict::kDegraded;
  return c;
}

// "N of M <what> (P%)".
std::string share_text(const HealthCheck& c, const char* what) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%zu of %zu %s (%.1f%%)", c.count, c.total, what, 100.0 * c.share);
  return buf;
}

}  // namespace

const char* health_verdict_name(HealthVerdict verdict) {
  switch (verdict) {
    case HealthVerdict::kOk: return "ok";
    case HealthVerdict::kDegraded: return "degraded";
    case HealthVerdict::kLost: return "lost";
  }
  return "?";
}

HealthInputs health_inputs(const FilterStats& filter, const LoopStats& loop) {
  HealthInputs in;
  in.scans = filter.scans;
  in.updates = filter.updates;
  in.low_score_updates = filter.low_score_updates;
  in.guard_lost = filter.guard_lost;
  in.particle_updates = filter.particle_updates;
  in.unmatched = filter.unmatched;
  in.loop_added_to_graph = loop.added_to_graph;
  in.loop_rejected_inconsistent = loop.rejected_inconsistent;
  return in;
}

HealthReport assess_health(const HealthInputs& in) {
  using L = HealthLimits;
  HealthReport r;
  const std::string odometry = "check the odometry (its time offset to the laser, slip, under-reported turns) "
                               "and the laser's mounting pose";

  HealthCheck low = judge("low_score", in.low_score_updates, in.updates, L::kLowScoreDegraded, L::kLowScoreLost);
  if (low.level != HealthVerdict::kOk)
    low.reason = share_text(low, "filter updates") +
                 " matched their scan at under half the typical score: the filter keeps losing its map; " + odometry;
  r.checks.push_back(low);

  HealthCheck guard = judge("guard_lost", in.guard_lost, in.updates, L::kGuardLostDegraded, L::kGuardLostLost);
  if (guard.level != HealthVerdict::kOk)
    guard.reason = "the tracking guard found the filter lost at " + share_text(guard, "filter updates") +
                   ": the odometry left every particle beyond the scan matcher's reach; " + odometry +
                   ", or lower linear_update_m / angular_update_rad";
  r.checks.push_back(guard);

  HealthCheck unmatched =
      judge("unmatched", in.unmatched, in.particle_updates, L::kUnmatchedDegraded, L::kUnmatchedLost);
  if (unmatched.level != HealthVerdict::kOk)
    unmatched.reason = share_text(unmatched, "particle updates") +
                       " matched nothing on their own map: particles far from where their map puts them; " +
                       odometry;
  r.checks.push_back(unmatched);

  HealthCheck loop = judge("loop_inconsistent", in.loop_rejected_inconsistent, in.loop_added_to_graph,
                           L::kLoopInconsistentDegraded, L::kLoopInconsistentLost);
  if (loop.level != HealthVerdict::kOk)
    loop.reason = share_text(loop, "loop closures taken into the pose graph") +
                  " were pruned as inconsistent: the path between loops is likely wrong (or places repeat); "
                  "look for doubled walls in the map";
  r.checks.push_back(loop);

  // Every scan of a long run without a second update, as a share of 1: degraded at 1, never lost.
  const bool still = in.scans >= L::kNoMotionMinScans && in.updates <= 1;
  HealthCheck motion = judge("no_motion", still ? in.scans : 0, in.scans, 1.0, 0.0);
  if (motion.level != HealthVerdict::kOk)
    motion.reason = "the odometry never moved over the run's " + std::to_string(in.scans) +
                    " scans, so the map is the first scan alone: if the robot moved, its odometry is missing or "
                    "stuck";
  r.checks.push_back(motion);

  HealthCheck tracker = judge("tracker", in.tracker_corrections, in.tracker_scans, L::kTrackerDegraded, 0.0);
  if (tracker.level != HealthVerdict::kOk)
    tracker.reason = "the laser corrected the odometry beyond the tracker's threshold on " +
                     share_text(tracker, "scans") + ": the odometry is off (time offset, slip, scale, or none)";
  r.checks.push_back(tracker);

  std::vector<const HealthCheck*> bad;
  for (const HealthCheck& c : r.checks) {
    r.verdict = std::max(r.verdict, c.level);
    if (c.level != HealthVerdict::kOk) bad.push_back(&c);
  }
  std::stable_sort(bad.begin(), bad.end(), [](const HealthCheck* a, const HealthCheck* b) { return a->level > b->level; });
  for (const HealthCheck* c : bad) r.reasons.push_back(c->reason);
  return r;
}

}  // namespace rbpf
