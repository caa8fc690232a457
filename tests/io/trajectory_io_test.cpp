// Trajectory and relations files: exact text, round trips, comments, errors.
#include "io/eval/relations.h"
#include "io/trajectory_io.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "io_test_util.h"

namespace rbpf {
namespace {

using test::TempDir;

// Runs f, expects std::runtime_error with exactly `message`.
template <typename F>
void expect_error(F f, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected: " << message;
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(TrajectoryIo, WritesSixDecimals) {
  TempDir dir;
  const std::string path = dir.file("traj.txt");
  write_trajectory(path, {{1.5, {1.0, -2.0, 0.25}}, {976052857.3375301, {0.1234567, 0.0, -3.0}}});
  EXPECT_EQ(test::read_bytes(path),
            "1.500000 1.000000 -2.000000 0.250000\n"
            "976052857.337530 0.123457 0.000000 -3.000000\n");
}

TEST(TrajectoryIo, RoundTrip) {
  TempDir dir;
  const std::string path = dir.file("traj.txt");
  std::vector<TimedPose> poses;
  for (int i = 0; i < 100; ++i) poses.push_back({1000.0 + i * 0.125, {i * 0.5, -i * 0.25, (i % 7) * 0.375 - 1.0}});
  write_trajectory(path, poses);
  const std::vector<TimedPose> back = read_trajectory(path);
  ASSERT_EQ(back.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {  // all values are exact in 6 decimals
    EXPECT_EQ(back[i].timestamp_s, poses[i].timestamp_s);
    EXPECT_EQ(back[i].pose.x, poses[i].pose.x);
    EXPECT_EQ(back[i].pose.y, poses[i].pose.y);
    EXPECT_EQ(back[i].pose.theta, poses[i].pose.theta);
  }
}

TEST(TrajectoryIo, EmptyTrajectory) {
  TempDir dir;
  const std::string path = dir.file("empty.txt");
  write_trajectory(path, {});
  EXPECT_EQ(test::read_bytes(path), "");
  EXPECT_TRUE(read_trajectory(path).empty());
}

TEST(TrajectoryIo, CommentsAndBlankLines) {
  TempDir dir;
  const std::string path = dir.file("traj.txt");
  test::write_bytes(path, "# timestamp x y theta\n\n  \n1 2 3 0.5\r\n  # indented comment\n2\t3 4 -0.5");
  const auto poses = read_trajectory(path);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].timestamp_s, 1.0);
  EXPECT_EQ(poses[0].pose.x, 2.0);
  EXPECT_EQ(poses[0].pose.y, 3.0);
  EXPECT_EQ(poses[0].pose.theta, 0.5);
  EXPECT_EQ(poses[1].pose.theta, -0.5);
}

TEST(TrajectoryIo, GzippedTrajectoryIsRead) {
  TempDir dir;
  const std::string path = dir.file("traj.txt.gz");
  test::write_gz(path, "1 2 3 0.5\n");
  ASSERT_EQ(read_trajectory(path).size(), 1u);
}

TEST(TrajectoryIo, Errors) {
  TempDir dir;
  const std::string path = dir.file("bad.txt");
  test::write_bytes(path, "1 2 3 0.5\n# ok\n1 2 3\n");
  expect_error([&] { read_trajectory(path); }, path + ":3: expected 4 fields (timestamp x y theta), got 3");
  test::write_bytes(path, "1 2 3 0.5 9\n");
  expect_error([&] { read_trajectory(path); }, path + ":1: expected 4 fields (timestamp x y theta), got 5");
  test::write_bytes(path, "1 2 3 0.5\n1 two 3 0.5\n");
  expect_error([&] { read_trajectory(path); }, path + ":2: field 2 (x) 'two' is not a number");
  test::write_bytes(path, "nan 2 3 0.5\n");
  expect_error([&] { read_trajectory(path); }, path + ":1: field 1 (timestamp) 'nan' is not finite");
  test::write_bytes(path, "1 2 3 1.5.\n");
  expect_error([&] { read_trajectory(path); }, path + ":1: field 4 (theta) '1.5.' is not a number");
  const std::string missing = dir.file("missing.txt");
  expect_error([&] { read_trajectory(missing); }, "cannot open " + missing + ": No such file or directory");
  const std::string unwritable = dir.file("no/such/dir/traj.txt");
  expect_error([&] { write_trajectory(unwritable, {{1, {0, 0, 0}}}); },
               "cannot write " + unwritable + ": No such file or directory");
}

TEST(Relations, ReadTheBenchmarkFormat) {
  TempDir dir;
  const std::string path = dir.file("r.relations");
  test::write_bytes(path,
                    "976052905.167303 976052911.885496 -0.056990 -0.128430 0.000000 0.000000 0.000000 -1.682210\n"
                    "976052896.784509 976052905.167303 -0.153130 -0.051420 0.000000 0.000000 0.000000 -2.405850\n");
  const auto rel = read_relations(path);
  ASSERT_EQ(rel.size(), 2u);
  EXPECT_DOUBLE_EQ(rel[0].t1_s, 976052905.167303);
  EXPECT_DOUBLE_EQ(rel[0].t2_s, 976052911.885496);
  EXPECT_DOUBLE_EQ(rel[0].delta.x, -0.056990);
  EXPECT_DOUBLE_EQ(rel[0].delta.y, -0.128430);
  EXPECT_DOUBLE_EQ(rel[0].delta.theta, -1.682210);
  EXPECT_DOUBLE_EQ(rel[1].delta.theta, -2.405850);
}

TEST(Relations, WriteAndReadBack) {
  TempDir dir;
  const std::string path = dir.file("r.relations");
  const std::vector<Relation> rel = {{1.5, 2.25, {0.125, -0.5, 0.75}}, {2.25, 3.0, {-1.0, 0.0, -3.0}}};
  write_relations(path, rel);
  EXPECT_EQ(test::read_bytes(path),
            "1.500000 2.250000 0.125000 -0.500000 0.000000 0.000000 0.000000 0.750000\n"
            "2.250000 3.000000 -1.000000 0.000000 0.000000 0.000000 0.000000 -3.000000\n");
  const auto back = read_relations(path);
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].t1_s, rel[i].t1_s);
    EXPECT_EQ(back[i].t2_s, rel[i].t2_s);
    EXPECT_EQ(back[i].delta.x, rel[i].delta.x);
    EXPECT_EQ(back[i].delta.y, rel[i].delta.y);
    EXPECT_EQ(back[i].delta.theta, rel[i].delta.theta);
  }
}

TEST(Relations, Errors) {
  TempDir dir;
  const std::string path = dir.file("bad.relations");
  test::write_bytes(path, "1 2 0 0 0 0 0 0\n1 2 0 0 0 0 0\n");
  expect_error([&] { read_relations(path); }, path + ":2: expected 8 fields (t1 t2 x y z roll pitch yaw), got 7");
  test::write_bytes(path, "1 2 0 0 0 0 0 yaw\n");
  expect_error([&] { read_relations(path); }, path + ":1: field 8 (yaw) 'yaw' is not a number");
  test::write_bytes(path, "1 inf 0 0 0 0 0 0\n");
  expect_error([&] { read_relations(path); }, path + ":1: field 2 (t2) 'inf' is not finite");
  const std::string missing = dir.file("missing.relations");
  EXPECT_THROW(read_relations(missing), std::runtime_error);
  EXPECT_THROW(write_relations(dir.file("x/y.relations"), {}), std::runtime_error);
}

}  // namespace
}  // namespace rbpf
