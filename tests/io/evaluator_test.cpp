// evaluate_relations: a tiny example worked out by hand, the matching rules,
// and the odometry-only baseline of the benchmark datasets (SOURCES.md).
#include "io/eval/evaluator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <string>
#include <vector>

#include "io/log/carmen_reader.h"
#include "io_test_util.h"

namespace rbpf {
namespace {

// Three poses: start at the origin, drive 1 m along x turning left by 90
// degrees, then 1 m along the world y axis.
const std::vector<TimedPose> kTraj = {
    {0.0, {0.0, 0.0, 0.0}},
    {1.0, {1.0, 0.0, kPi / 2}},
    {2.0, {1.0, 1.0, kPi / 2}},
};

// By hand: x0⁻¹⊕x1 = (1, 0, pi/2); x1⁻¹⊕x2 = (1, 0, 0) (1 m straight ahead).
//  r1 claims (1, 0.3, pi/2 - 0.2): trans error 0.3, rot error 0.2.
//  r2 claims (0.5, 0.5, 0.1):      trans error |(0.5, -0.5)| = sqrt(0.5), rot error 0.1.
const std::vector<Relation> kRel = {
    {0.0, 1.0, {1.0, 0.3, kPi / 2 - 0.2}},
    {1.0, 2.0, {0.5, 0.5, 0.1}},
};

TEST(Evaluator, TinyExampleByHand) {
  const EvaluationResult r = evaluate_relations(kTraj, kRel);
  EXPECT_EQ(r.relations, 2u);
  EXPECT_EQ(r.matched, 2u);
  // With two samples a, b: mean (a+b)/2, sample std |a-b|/sqrt(2).
  EXPECT_NEAR(r.trans_m.mean, 0.503553390593274, 1e-12);    // (0.3 + 0.707106781186548) / 2
  EXPECT_NEAR(r.trans_m.stddev, 0.287867965644036, 1e-12);  // 0.407106781186548 / 1.414213562373095
  EXPECT_NEAR(r.trans_sq_m2.mean, 0.295, 1e-12);            // (0.09 + 0.5) / 2
  EXPECT_NEAR(r.trans_sq_m2.stddev, 0.289913780286484, 1e-12);  // 0.41 / sqrt(2)
  EXPECT_NEAR(r.rot_rad.mean, 0.15, 1e-12);
  EXPECT_NEAR(r.rot_rad.stddev, 0.070710678118655, 1e-12);   // 0.1 / sqrt(2)
  EXPECT_NEAR(r.rot_sq_rad2.mean, 0.025, 1e-12);             // (0.04 + 0.01) / 2
  EXPECT_NEAR(r.rot_sq_rad2.stddev, 0.021213203435596, 1e-12);  // 0.03 / sqrt(2)
  EXPECT_NEAR(r.rot_deg.mean, 8.594366926962348, 1e-9);      // 0.15 rad
  EXPECT_NEAR(r.rot_deg.stddev, 4.051423422706978, 1e-9);    // 0.0707106781 rad
}

TEST(Evaluator, NearestTimestampAndUnsortedInput) {
  // Relation times off by up to 0.4 s still pick the same poses.
  const std::vector<Relation> shifted = {{0.3, 0.6, kRel[0].delta}, {1.4, 2.4, kRel[1].delta}};
  std::vector<TimedPose> shuffled = {kTraj[2], kTraj[0], kTraj[1]};
  const EvaluationResult a = evaluate_relations(kTraj, kRel);
  const EvaluationResult b = evaluate_relations(shuffled, shifted);
  EXPECT_EQ(b.matched, 2u);
  EXPECT_DOUBLE_EQ(b.trans_m.mean, a.trans_m.mean);
  EXPECT_DOUBLE_EQ(b.trans_m.stddev, a.trans_m.stddev);
  EXPECT_DOUBLE_EQ(b.rot_rad.mean, a.rot_rad.mean);
}

TEST(Evaluator, TieGoesToTheEarlierPose) {
  // t1 = 0.5 is equally far from poses 0 and 1: pose 0 is used, so this is r1 again.
  const EvaluationResult r = evaluate_relations(kTraj, {{0.5, 1.0, kRel[0].delta}});
  ASSERT_EQ(r.matched, 1u);
  EXPECT_NEAR(r.trans_m.mean, 0.3, 1e-12);
  EXPECT_NEAR(r.rot_rad.mean, 0.2, 1e-12);
  EXPECT_EQ(r.trans_m.stddev, 0.0);  // n < 2
}

TEST(Evaluator, DuplicateTimestampsUseTheFirstPose) {
  std::vector<TimedPose> traj = kTraj;
  traj.insert(traj.begin() + 2, {1.0, {5.0, 5.0, 0.0}});  // a second pose stamped 1.0
  const EvaluationResult r = evaluate_relations(traj, kRel);
  const EvaluationResult expected = evaluate_relations(kTraj, kRel);
  EXPECT_DOUBLE_EQ(r.trans_m.mean, expected.trans_m.mean);
  EXPECT_DOUBLE_EQ(r.rot_rad.mean, expected.rot_rad.mean);
}

TEST(Evaluator, RelationsTooFarFromAnyPoseAreNotMatched) {
  std::vector<Relation> rel = kRel;
  rel.push_back({1.0, 5.0, {0, 0, 0}});   // t2 3 s after the last pose
  rel.push_back({-0.6, 1.0, {0, 0, 0}});  // t1 0.6 s before the first
  const EvaluationResult r = evaluate_relations(kTraj, rel);
  EXPECT_EQ(r.relations, 4u);
  EXPECT_EQ(r.matched, 2u);
  EXPECT_NEAR(r.trans_m.mean, 0.503553390593274, 1e-12);
  EvaluationOptions loose;
  loose.max_time_offset_s = 10.0;
  EXPECT_EQ(evaluate_relations(kTraj, rel, loose).matched, 4u);
}

TEST(Evaluator, RotationErrorWrapsAround) {
  // Estimated yaw change 3.1 rad, true -3.1 rad: they differ by 2*pi - 6.2.
  const std::vector<TimedPose> traj = {{0.0, {0, 0, 0}}, {1.0, {0, 0, 3.1}}};
  const EvaluationResult r = evaluate_relations(traj, {{0.0, 1.0, {0, 0, -3.1}}});
  ASSERT_EQ(r.matched, 1u);
  EXPECT_NEAR(r.rot_rad.mean, 2 * kPi - 6.2, 1e-12);
  EXPECT_NEAR(r.trans_m.mean, 0.0, 1e-12);
}

TEST(Evaluator, EmptyInputs) {
  const EvaluationResult a = evaluate_relations({}, kRel);
  EXPECT_EQ(a.relations, 2u);
  EXPECT_EQ(a.matched, 0u);
  EXPECT_EQ(a.trans_m.mean, 0.0);
  const EvaluationResult b = evaluate_relations(kTraj, {});
  EXPECT_EQ(b.relations, 0u);
  EXPECT_EQ(b.matched, 0u);
  // Non-finite times are never matched and do not break the search.
  const EvaluationResult c = evaluate_relations({{NAN, {0, 0, 0}}, kTraj[0], kTraj[1], kTraj[2]},
                                                {{NAN, 1.0, {0, 0, 0}}, kRel[0]});
  EXPECT_EQ(c.matched, 1u);
  EXPECT_NEAR(c.trans_m.mean, 0.3, 1e-12);
}

// --- Odometry-only baseline on the benchmark logs --------------------------------

// Expects `actual` to round to `table` at the table's number of decimals.
void expect_rounds_to(double actual, const std::string& table, const std::string& what) {
  const size_t dot = table.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(table.size() - dot - 1);
  const double half_ulp = 0.5 * std::pow(10.0, -decimals);
  EXPECT_LE(std::fabs(actual - std::stod(table)), half_ulp * (1 + 1e-9))
      << what << ": got " << actual << ", SOURCES.md says " << table;
}

struct Baseline {
  const char* name;
  size_t relations;
  const char* trans_mean;
  const char* trans_std;
  const char* trans_sq_mean;
  const char* trans_sq_std;
  const char* rot_mean;
  const char* rot_std;
  const char* rot_sq_mean;
  const char* rot_sq_std;
};

// The "Odometry-only baseline" table of shared/datasets/SOURCES.md.
const Baseline kBaselines[] = {
    {"intel", 2984, "7.3702", "14.3515", "260.2177", "781.4307", "0.6836", "0.9390", "1.34867", "2.28161"},
    {"aces", 1279, "0.5493", "2.6755", "7.4544", "45.7014", "0.0406", "0.1136", "0.01453", "0.07316"},
    {"mit-killian", 4677, "50.3191", "128.1549", "18952.18", "58864.87", "0.1615", "0.4717", "0.24858", "1.09356"},
};

// Names the case in gtest output instead of dumping the struct's bytes.
void PrintTo(const Baseline& b, std::ostream* os) { *os << b.name; }

class OdometryBaseline : public ::testing::TestWithParam<Baseline> {};

TEST_P(OdometryBaseline, MatchesSourcesTable) {
  const Baseline& b = GetParam();
  const std::string log = test::dataset_path(std::string(b.name) + ".clf.gz");
  const std::string rel_path = test::dataset_path(std::string(b.name) + ".relations");
  if (log.empty() || rel_path.empty())
    GTEST_SKIP() << b.name << " dataset not found (set RBPF_DATASETS or add ../shared/datasets)";

  // The odometry trajectory: timestamp and odometry triple of every FLASER line.
  std::vector<TimedPose> traj;
  CarmenReaderOptions strict;
  strict.strict = true;
  CarmenReader reader(log, strict);
  LaserScan scan;
  while (reader.next_scan(scan)) traj.push_back({scan.timestamp_s, scan.odometry});
  ASSERT_TRUE(reader.stats().stream_error.empty()) << reader.stats().stream_error;
  const std::vector<Relation> rel = read_relations(rel_path);

  const EvaluationResult r = evaluate_relations(traj, rel);
  EXPECT_EQ(r.relations, b.relations);
  EXPECT_EQ(r.matched, b.relations);
  std::printf("%s: N=%zu trans %.4f +- %.4f, trans_sq %.4f +- %.4f, rot %.4f +- %.4f, rot_sq %.5f +- %.5f\n",
              b.name, r.matched, r.trans_m.mean, r.trans_m.stddev, r.trans_sq_m2.mean, r.trans_sq_m2.stddev,
              r.rot_rad.mean, r.rot_rad.stddev, r.rot_sq_rad2.mean, r.rot_sq_rad2.stddev);
  expect_rounds_to(r.trans_m.mean, b.trans_mean, "trans mean");
  expect_rounds_to(r.trans_m.stddev, b.trans_std, "trans std");
  expect_rounds_to(r.trans_sq_m2.mean, b.trans_sq_mean, "trans_sq mean");
  expect_rounds_to(r.trans_sq_m2.stddev, b.trans_sq_std, "trans_sq std");
  expect_rounds_to(r.rot_rad.mean, b.rot_mean, "rot mean");
  expect_rounds_to(r.rot_rad.stddev, b.rot_std, "rot std");
  expect_rounds_to(r.rot_sq_rad2.mean, b.rot_sq_mean, "rot_sq mean");
  expect_rounds_to(r.rot_sq_rad2.stddev, b.rot_sq_std, "rot_sq std");
  EXPECT_NEAR(r.rot_deg.mean, r.rot_rad.mean * 180.0 / kPi, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Datasets, OdometryBaseline, ::testing::ValuesIn(kBaselines),
                         [](const ::testing::TestParamInfo<Baseline>& info) {
                           std::string n = info.param.name;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace rbpf
