// assess_health on hand-made counters: every verdict reachable from each
// check, the levels' edges (a share just under and at each level), the
// minimum number of events, wholes of 0 not judged, the worst check deciding
// and its reason first; health_inputs copying the counters it reads.
#include "core/health.h"

#include <string>

#include <gtest/gtest.h>

namespace rbpf {
namespace {

using L = HealthLimits;

const HealthCheck& check(const HealthReport& r, const std::string& name) {
  for (const HealthCheck& c : r.checks)
    if (c.name == name) return c;
  ADD_FAILURE() << "no check " << name;
  static const HealthCheck none;
  return none;
}

TEST(HealthTest, NothingCountedIsOkAndEveryCheckIsListed) {
  const HealthReport r = assess_health(HealthInputs{});
  EXPECT_EQ(r.verdict, HealthVerdict::kOk);
  EXPECT_TRUE(r.reasons.empty());
  ASSERT_EQ(r.checks.size(), 6u);
  const char* names[] = {"low_score", "guard_lost", "unmatched", "loop_inconsistent", "no_motion", "tracker"};
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(r.checks[i].name, names[i]);
    EXPECT_EQ(r.checks[i].total, 0u);
    EXPECT_EQ(r.checks[i].share, 0.0);  // no division by zero
    EXPECT_TRUE(r.checks[i].reason.empty());
  }
  EXPECT_STREQ(health_verdict_name(HealthVerdict::kOk), "ok");
  EXPECT_STREQ(health_verdict_name(HealthVerdict::kDegraded), "degraded");
  EXPECT_STREQ(health_verdict_name(HealthVerdict::kLost), "lost");
}

// The level of check `name` when `count` of `total` events are set by `set`.
template <class Set>
HealthVerdict level_of(const std::string& name, size_t count, size_t total, Set set) {
  HealthInputs in;
  set(in, count, total);
  return check(assess_health(in), name).level;
}

struct Case {
  const char* name;
  double degraded, lost;  // lost 0: never
  void (*set)(HealthInputs&, size_t, size_t);
};

const Case kCases[] = {
    {"low_score", L::kLowScoreDegraded, L::kLowScoreLost,
     [](HealthInputs& in, size_t n, size_t of) { in.low_score_updates = n, in.updates = of; }},
    {"guard_lost", L::kGuardLostDegraded, L::kGuardLostLost,
     [](HealthInputs& in, size_t n, size_t of) { in.guard_lost = n, in.updates = of; }},
    {"unmatched", L::kUnmatchedDegraded, L::kUnmatchedLost,
     [](HealthInputs& in, size_t n, size_t of) { in.unmatched = n, in.particle_updates = of; }},
    {"loop_inconsistent", L::kLoopInconsistentDegraded, L::kLoopInconsistentLost,
     [](HealthInputs& in, size_t n, size_t of) { in.loop_rejected_inconsistent = n, in.loop_added_to_graph = of; }},
    {"tracker", L::kTrackerDegraded, 0.0,
     [](HealthInputs& in, size_t n, size_t of) { in.tracker_corrections = n, in.tracker_scans = of; }},
};

TEST(HealthTest, EachCheckDegradesAtItsLevelAndNotJustUnder) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    // A whole of 10000: the level's count exactly, and one event fewer.
    const size_t total = 10000;
    const size_t at = static_cast<size_t>(c.degraded * total + 0.5);
    ASSERT_GE(at, L::kMinEvents + 1);
    EXPECT_EQ(level_of(c.name, at - 1, total, c.set), HealthVerdict::kOk);
    EXPECT_EQ(level_of(c.name, at, total, c.set), HealthVerdict::kDegraded);
  }
}

TEST(HealthTest, EachCheckThatCanTellItIsLostSaysSoAtItsLevel) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    const size_t total = 10000;
    if (c.lost == 0.0) {  // the tracker only points at the odometry: every scan corrected is still degraded
      EXPECT_EQ(level_of(c.name, total, total, c.set), HealthVerdict::kDegraded);
      continue;
    }
    const size_t at = static_cast<size_t>(c.lost * total + 0.5);
    EXPECT_EQ(level_of(c.name, at - 1, total, c.set), HealthVerdict::kDegraded);
    EXPECT_EQ(level_of(c.name, at, total, c.set), HealthVerdict::kLost);
    EXPECT_EQ(level_of(c.name, total, total, c.set), HealthVerdict::kLost);
  }
}

TEST(HealthTest, FewerThanTheMinimumOfEventsIsNeverJudged) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    // Two of two: a share of 100%, but two events.
    EXPECT_EQ(level_of(c.name, L::kMinEvents - 1, L::kMinEvents - 1, c.set), HealthVerdict::kOk);
    EXPECT_NE(level_of(c.name, L::kMinEvents, L::kMinEvents, c.set), HealthVerdict::kOk);
  }
}

TEST(HealthTest, ALongRunWhoseOdometryNeverMovedIsDegraded) {
  HealthInputs in;
  in.scans = L::kNoMotionMinScans;
  in.updates = 1;  // the first scan's alone
  HealthReport r = assess_health(in);
  EXPECT_EQ(r.verdict, HealthVerdict::kDegraded);
  EXPECT_EQ(check(r, "no_motion").count, L::kNoMotionMinScans);
  EXPECT_EQ(check(r, "no_motion").share, 1.0);
  ASSERT_EQ(r.reasons.size(), 1u);
  EXPECT_NE(r.reasons[0].find("never moved over the run's 100 scans"), std::string::npos) << r.reasons[0];
  in.scans = L::kNoMotionMinScans - 1;  // too short to tell
  EXPECT_EQ(assess_health(in).verdict, HealthVerdict::kOk);
  in.scans = 100000;
  in.updates = 2;  // it moved once: not this check's case
  r = assess_health(in);
  EXPECT_EQ(r.verdict, HealthVerdict::kOk);
  EXPECT_EQ(check(r, "no_motion").count, 0u);
}

TEST(HealthTest, TheWorstCheckDecidesAndItsReasonComesFirst) {
  HealthInputs in;
  in.updates = 1000;
  in.guard_lost = 20;         // 2%: degraded
  in.low_score_updates = 300; // 30%: lost
  in.particle_updates = 30000;
  in.unmatched = 10;          // 0.03%: ok
  const HealthReport r = assess_health(in);
  EXPECT_EQ(r.verdict, HealthVerdict::kLost);
  ASSERT_EQ(r.reasons.size(), 2u);
  EXPECT_NE(r.reasons[0].find("300 of 1000 filter updates (30.0%)"), std::string::npos) << r.reasons[0];
  EXPECT_NE(r.reasons[1].find("tracking guard"), std::string::npos) << r.reasons[1];
  EXPECT_NE(r.reasons[1].find("20 of 1000 filter updates (2.0%)"), std::string::npos) << r.reasons[1];
  EXPECT_EQ(check(r, "guard_lost").reason, r.reasons[1]);
  EXPECT_TRUE(check(r, "unmatched").reason.empty());
  EXPECT_DOUBLE_EQ(check(r, "unmatched").share, 10.0 / 30000.0);
  EXPECT_EQ(check(r, "tracker").total, 0u);  // no tracker: not judged

  in.low_score_updates = 0;
  EXPECT_EQ(assess_health(in).verdict, HealthVerdict::kDegraded);
  in.guard_lost = 0;
  EXPECT_EQ(assess_health(in).verdict, HealthVerdict::kOk);
}

TEST(HealthTest, InputsAreTheRunsCounters) {
  FilterStats f;
  f.scans = 40;
  f.updates = 11;
  f.low_score_updates = 2;
  f.guard_lost = 3;
  f.particle_updates = 330;
  f.unmatched = 4;
  f.guard_searches = 99;  // not an input
  LoopStats l;
  l.added_to_graph = 7;
  l.rejected_inconsistent = 5;
  l.rejected_ambiguous = 50;  // not an input: a search refusing to guess says nothing of the map
  const HealthInputs in = health_inputs(f, l);
  EXPECT_EQ(in.scans, 40u);
  EXPECT_EQ(in.updates, 11u);
  EXPECT_EQ(in.low_score_updates, 2u);
  EXPECT_EQ(in.guard_lost, 3u);
  EXPECT_EQ(in.particle_updates, 330u);
  EXPECT_EQ(in.unmatched, 4u);
  EXPECT_EQ(in.loop_added_to_graph, 7u);
  EXPECT_EQ(in.loop_rejected_inconsistent, 5u);
  EXPECT_EQ(in.tracker_scans, 0u);
  EXPECT_EQ(in.tracker_corrections, 0u);
}

}  // namespace
}  // namespace rbpf
