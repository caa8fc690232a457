// The live input's decoders on good, foreign, truncated and lying messages.
#include "lcm/input_decoder.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "bot_core/planar_lidar_t.hpp"
#include "bot_core/pose_t.hpp"
#include "rbpf_lcm/slam_status_t.hpp"

namespace rbpf {
namespace {

template <class M>
std::vector<uint8_t> encode(const M& m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

bot_core::planar_lidar_t lidar(int n) {
  bot_core::planar_lidar_t m;
  m.utime = 1234567;
  m.nranges = n;
  for (int i = 0; i < n; ++i) m.ranges.push_back(0.5f * i);
  m.nintensities = 0;
  m.rad0 = -1.5f;
  m.radstep = 0.01f;
  return m;
}

bot_core::pose_t pose(double x, double y, double yaw) {
  bot_core::pose_t m{};
  m.utime = 42;
  m.pos[0] = x;
  m.pos[1] = y;
  m.orientation[0] = std::cos(yaw / 2);
  m.orientation[3] = std::sin(yaw / 2);
  return m;
}

// Writes a big-endian int32 at `offset`.
void poke32(std::vector<uint8_t>& b, size_t offset, int32_t v) {
  for (int i = 0; i < 4; ++i) b[offset + i] = static_cast<uint8_t>(static_cast<uint32_t>(v) >> (24 - 8 * i));
}

TEST(InputDecoderTest, DecodesALaserScan) {
  bot_core::planar_lidar_t m = lidar(5);
  m.ranges[1] = std::numeric_limits<float>::quiet_NaN();  // ranges may be anything
  m.nintensities = 2;
  m.intensities = {1.f, 2.f};
  const std::vector<uint8_t> b = encode(m);
  LidarMessage out;
  ASSERT_EQ(decode_planar_lidar(b.data(), b.size(), out), "");
  EXPECT_EQ(out.utime, 1234567);
  EXPECT_EQ(out.ranges_m.size(), 5u);
  EXPECT_TRUE(std::isnan(out.ranges_m[1]));
  EXPECT_EQ(out.start_angle_rad, static_cast<double>(-1.5f));
  EXPECT_EQ(out.angle_increment_rad, static_cast<double>(0.01f));
}

TEST(InputDecoderTest, RefusesForeignTruncatedAndLyingLaserMessages) {
  LidarMessage out;
  rbpf_lcm::slam_status_t other{};
  const std::vector<uint8_t> foreign = encode(other);
  EXPECT_NE(decode_planar_lidar(foreign.data(), foreign.size(), out).find("fingerprint"), std::string::npos);
  EXPECT_NE(decode_planar_lidar(nullptr, 0, out), "");

  const std::vector<uint8_t> good = encode(lidar(10));
  for (size_t cut : {size_t{7}, size_t{20}, good.size() - 1})
    EXPECT_NE(decode_planar_lidar(good.data(), cut, out), "") << "cut at " << cut;
  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  EXPECT_NE(decode_planar_lidar(longer.data(), longer.size(), out), "");

  // nranges claims 2^31 - 1 beams in a 72-byte message: refused before any allocation.
  std::vector<uint8_t> lying = good;
  poke32(lying, 16, std::numeric_limits<int32_t>::max());
  EXPECT_NE(decode_planar_lidar(lying.data(), lying.size(), out).find("does not fit"), std::string::npos);
  poke32(lying, 16, -5);
  EXPECT_NE(decode_planar_lidar(lying.data(), lying.size(), out), "");
  std::vector<uint8_t> lying_m = good;
  poke32(lying_m, 20 + 4 * 10, 1 << 30);
  EXPECT_NE(decode_planar_lidar(lying_m.data(), lying_m.size(), out).find("nintensities"), std::string::npos);

  bot_core::planar_lidar_t nan_angle = lidar(3);
  nan_angle.radstep = std::numeric_limits<float>::infinity();
  const std::vector<uint8_t> b = encode(nan_angle);
  EXPECT_NE(decode_planar_lidar(b.data(), b.size(), out).find("non-finite"), std::string::npos);
  const std::vector<uint8_t> empty = encode(lidar(0));
  EXPECT_NE(decode_planar_lidar(empty.data(), empty.size(), out).find("no ranges"), std::string::npos);
}

TEST(InputDecoderTest, AHugeScanDecodes) {
  const std::vector<uint8_t> b = encode(lidar(100000));
  LidarMessage out;
  ASSERT_EQ(decode_planar_lidar(b.data(), b.size(), out), "");
  EXPECT_EQ(out.ranges_m.size(), 100000u);
}

TEST(InputDecoderTest, DecodesOdometryHeading) {
  OdometryMessage out;
  for (double yaw : {0.0, 0.3, -2.0, 3.1}) {
    const std::vector<uint8_t> b = encode(pose(1.5, -2.0, yaw));
    ASSERT_EQ(decode_pose(b.data(), b.size(), out), "");
    EXPECT_EQ(out.utime, 42);
    EXPECT_EQ(out.pose.x, 1.5);
    EXPECT_EQ(out.pose.y, -2.0);
    EXPECT_NEAR(out.pose.theta, yaw, 1e-12);
  }
}

TEST(InputDecoderTest, RefusesBadOdometry) {
  OdometryMessage out;
  const std::vector<uint8_t> good = encode(pose(0, 0, 0));
  EXPECT_NE(decode_pose(good.data(), good.size() - 1, out), "");
  bot_core::pose_t zero_q = pose(0, 0, 0);
  zero_q.orientation[0] = 0.0;
  std::vector<uint8_t> b = encode(zero_q);
  EXPECT_NE(decode_pose(b.data(), b.size(), out).find("unit quaternion"), std::string::npos);
  bot_core::pose_t nan_pos = pose(0, 0, 0);
  nan_pos.pos[1] = std::numeric_limits<double>::quiet_NaN();
  b = encode(nan_pos);
  EXPECT_NE(decode_pose(b.data(), b.size(), out).find("non-finite"), std::string::npos);
  const std::vector<uint8_t> laser = encode(lidar(3));
  EXPECT_NE(decode_pose(laser.data(), laser.size(), out).find("fingerprint"), std::string::npos);
}

TEST(InputDecoderTest, MicrosecondsRoundTrip) {
  EXPECT_EQ(utime_of(976052857.546), 976052857546000);
  EXPECT_EQ(utime_of(-0.0000015), -2);
  EXPECT_DOUBLE_EQ(seconds_of(1500000), 1.5);
}

}  // namespace
}  // namespace rbpf
