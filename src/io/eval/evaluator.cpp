// Relative-pose metric (Kümmerle et al. 2009), see evaluator.h.
#include "io/eval/evaluator.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace rbpf {

namespace {

bool earlier(const TimedPose& a, const TimedPose& b) { return a.timestamp_s < b.timestamp_s; }

// Index of the pose nearest in time to t in a time-sorted, non-empty
// trajectory. On a tie the earlier pose wins; among equal timestamps the
// first one in the (stable-sorted) input.
size_t nearest_index(const std::vector<TimedPose>& traj, double t) {
  const auto it = std::lower_bound(traj.begin(), traj.end(), t,
                                   [](const TimedPose& p, double value) { return p.timestamp_s < value; });
  size_t i = static_cast<size_t>(it - traj.begin());
  if (i == traj.size()) return i - 1;
  if (i == 0) return 0;
  // traj[i-1] < t <= traj[i]; step back to the first pose with traj[i-1]'s time.
  const double before = t - traj[i - 1].timestamp_s;
  const double after = traj[i].timestamp_s - t;
  if (after < before) return i;
  size_t j = i - 1;
  while (j > 0 && traj[j - 1].timestamp_s == traj[j].timestamp_s) --j;
  return j;
}

ErrorStat mean_and_sample_std(const std::vector<double>& v) {
  ErrorStat s;
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) return s;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return s;
}

}  // namespace

EvaluationResult evaluate_relations(const std::vector<TimedPose>& trajectory,
                                    const std::vector<Relation>& relations,
                                    const EvaluationOptions& options) {
  EvaluationResult result;
  result.relations = relations.size();
  if (trajectory.empty()) return result;

  // Binary search needs time order; sort a copy only when the input is not
  // sorted. Poses without a finite timestamp can never be nearest: drop them.
  std::vector<TimedPose> sorted;
  const std::vector<TimedPose>* traj = &trajectory;
  const bool all_finite = std::all_of(trajectory.begin(), trajectory.end(),
                                      [](const TimedPose& p) { return std::isfinite(p.timestamp_s); });
  if (!all_finite || !std::is_sorted(trajectory.begin(), trajectory.end(), earlier)) {
    std::copy_if(trajectory.begin(), trajectory.end(), std::back_inserter(sorted),
                 [](const TimedPose& p) { return std::isfinite(p.timestamp_s); });
    std::stable_sort(sorted.begin(), sorted.end(), earlier);
    if (sorted.empty()) return result;
    traj = &sorted;
  }

  std::vector<double> trans, trans_sq, rot, rot_sq;
  for (const Relation& rel : relations) {
    const TimedPose& a = (*traj)[nearest_index(*traj, rel.t1_s)];
    const TimedPose& b = (*traj)[nearest_index(*traj, rel.t2_s)];
    if (!(std::fabs(a.timestamp_s - rel.t1_s) <= options.max_time_offset_s) ||
        !(std::fabs(b.timestamp_s - rel.t2_s) <= options.max_time_offset_s))
      continue;
    const Pose2 delta = between(a.pose, b.pose);
    const double et = std::hypot(delta.x - rel.delta.x, delta.y - rel.delta.y);
    const double er = std::fabs(normalize_angle(delta.theta - rel.delta.theta));
    trans.push_back(et);
    trans_sq.push_back(et * et);
    rot.push_back(er);
    rot_sq.push_back(er * er);
  }
  result.matched = trans.size();
  result.trans_m = mean_and_sample_std(trans);
  result.trans_sq_m2 = mean_and_sample_std(trans_sq);
  result.rot_rad = mean_and_sample_std(rot);
  result.rot_sq_rad2 = mean_and_sample_std(rot_sq);
  constexpr double kDegPerRad = 180.0 / kPi;
  result.rot_deg = {result.rot_rad.mean * kDegPerRad, result.rot_rad.stddev * kDegPerRad};
  return result;
}

}  // namespace rbpf
