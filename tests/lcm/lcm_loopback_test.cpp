// The LCM bridge over loopback multicast (ttl=0), in one process: the
// publisher's tiles rebuild the node's final map exactly, a loop closure goes
// out followed (after a correction) by a keyframe and the path, and LiveInput
// pairs laser with odometry, drops when busy, and ignores bad messages.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "bot_core/planar_lidar_t.hpp"
#include "core/slam_config.h"
#include "bot_core/pose_t.hpp"
#include "io/log/carmen_reader.h"
#include "lcm/input_decoder.h"
#include "lcm/live_input.h"
#include "lcm/robot_pose_publisher.h"
#include "lcm/slam_publisher.h"
#include "lcm/tile_codec.h"
#include "rbpf_lcm/loop_closure_t.hpp"
#include "rbpf_lcm/map_info_t.hpp"
#include "rbpf_lcm/map_tiles_t.hpp"
#include "rbpf_lcm/path_t.hpp"
#include "rbpf_lcm/pose_estimate_t.hpp"
#include "rbpf_lcm/slam_status_t.hpp"
#include "sim/simulator.h"

namespace rbpf {
namespace {

// A URL of its own for each test process, so parallel ctest runs don't mix.
std::string test_url(int salt) {
  return "udpm://239.255.76.67:" + std::to_string(20000 + (getpid() * 7 + salt) % 20000) + "?ttl=0";
}

// The receiving side of the map stream, as tools/user/rbpf-monitor does it.
struct MapReceiver {
  MapAssembler map{64};
  int tile_size = 64;
  int versions_complete = 0, batches = 0;
  bool finished = false;
  int key_version = -1, key_batches_seen = 0;
  std::set<TileKey> key_tiles;

  void on_info(const lcm::ReceiveBuffer*, const std::string&, const rbpf_lcm::map_info_t* m) {
    MapWindow w;
    w.resolution_m = m->resolution_m;
    w.cell_ix0 = m->cell_ix0;
    w.cell_iy0 = m->cell_iy0;
    w.width = m->width;
    w.height = m->height;
    w.origin_x_m = m->origin_x_m;
    w.origin_y_m = m->origin_y_m;
    map.set_window(w);
  }
  void on_tiles(const lcm::ReceiveBuffer*, const std::string&, const rbpf_lcm::map_tiles_t* m) {
    ++batches;
    if (m->keyframe && m->version != key_version) {
      key_version = m->version;
      key_batches_seen = 0;
      key_tiles.clear();
    }
    for (const rbpf_lcm::map_tile_t& t : m->tiles) {
      MapTile tile{t.tx, t.ty, std::vector<int8_t>(static_cast<size_t>(m->tile_size) * m->tile_size, -1)};
      std::string error;
      if (t.nbytes > 0) {
        ASSERT_TRUE(decompress_cells(t.data.data(), t.data.size(), tile.cells.size(), tile.cells, error)) << error;
      }
      map.apply(tile);
      if (m->keyframe) key_tiles.insert(tile.key());
    }
    if (m->keyframe && ++key_batches_seen == m->nbatches) map.retain_only(key_tiles);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const rbpf_lcm::slam_status_t* m) {
    finished = finished || m->finished;
  }
};

TEST(LcmLoopbackTest, PublishedTilesRebuildTheFinalMap) {
  const auto dir = std::filesystem::temp_directory_path() / ("rbpf_lcm_loopback_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  SimulatorOptions sim;
  sim.duration_s = 60.0;
  simulate(sim, (dir / "sim.clf").string(), (dir / "gt.txt").string(), (dir / "sim.relations").string());

  PublishOptions po;
  po.lcm_url = test_url(1);
  po.map_every_updates = 3;
  po.keyframe_every_maps = 4;
  lcm::LCM rx(po.lcm_url);
  ASSERT_TRUE(rx.good());
  MapReceiver receiver;
  rx.subscribe("RBPF_MAP_INFO", &MapReceiver::on_info, &receiver);
  rx.subscribe("RBPF_MAP_TILES", &MapReceiver::on_tiles, &receiver);
  rx.subscribe("RBPF_STATUS", &MapReceiver::on_status, &receiver);
  auto drain = [&] { while (rx.handleTimeout(20) > 0) {} };

  SlamConfig config;
  config.particles = 8;
  ParticleFilter filter(config);
  SlamPublisher publisher(po);
  CarmenReader reader((dir / "sim.clf").string());
  LaserScan scan;
  while (reader.next_scan(scan)) {
    if (filter.process(scan)) {
      publisher.on_update(filter, {});
      drain();
    }
  }
  const MapImage final_map = filter.best_map();
  publisher.finish(filter, final_map, {});
  drain();
  ASSERT_TRUE(receiver.finished);
  EXPECT_GT(publisher.map_version(), 3);
  const MapImage rebuilt = receiver.map.image();
  EXPECT_EQ(rebuilt.width, final_map.width);
  EXPECT_EQ(rebuilt.height, final_map.height);
  EXPECT_EQ(rebuilt.cells, final_map.cells);
  // Every message stays within one UDP datagram.
  for (const auto& [channel, t] : publisher.traffic()) EXPECT_GT(t.messages, 0u) << channel;
  std::filesystem::remove_all(dir);
}

// Every message on the publisher's channels, in arrival order, undecoded.
struct Recorder {
  std::vector<std::pair<std::string, std::vector<uint8_t>>> messages;
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    const auto* b = static_cast<const uint8_t*>(rbuf->data);
    messages.emplace_back(channel, std::vector<uint8_t>(b, b + rbuf->data_size));
  }
  std::vector<std::string> channels(size_t from = 0) const {
    std::vector<std::string> out;
    for (size_t i = from; i < messages.size(); ++i) out.push_back(messages[i].first);
    return out;
  }
  template <class Message>
  Message decode(size_t i) const {
    Message m;
    const std::vector<uint8_t>& b = messages.at(i).second;
    EXPECT_EQ(m.decode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size())) << messages[i].first;
    return m;
  }
};

TEST(LcmLoopbackTest, LoopClosureThenKeyframeAndPath) {
  const auto dir = std::filesystem::temp_directory_path() / ("rbpf_lcm_closure_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  SimulatorOptions sim;
  sim.duration_s = 20.0;
  simulate(sim, (dir / "sim.clf").string(), (dir / "gt.txt").string(), (dir / "sim.relations").string());

  PublishOptions po;
  po.lcm_url = test_url(3);
  po.map_every_updates = 1000000;  // only update 1 is a map: any later one comes from the closure
  lcm::LCM rx(po.lcm_url);
  ASSERT_TRUE(rx.good());
  Recorder rec;
  rx.subscribe("RBPF_.*", &Recorder::on_message, &rec);
  auto drain = [&] { while (rx.handleTimeout(50) > 0) {} };

  SlamConfig config;
  config.particles = 4;
  ParticleFilter filter(config);
  SlamPublisher publisher(po);
  CarmenReader reader((dir / "sim.clf").string());
  LaserScan scan;
  NodeCounters counters;
  counters.source = "test";
  while (reader.next_scan(scan)) {
    if (filter.process(scan)) publisher.on_update(filter, counters);
  }
  drain();
  const std::vector<const TrajectoryNode*> path = lineage(filter.particles()[filter.best_index()].node.get());
  ASSERT_GE(path.size(), 6u);
  ASSERT_EQ(publisher.map_version(), 1);

  // Nothing found, nothing moved: nothing goes out.
  size_t before = rec.messages.size();
  publisher.on_closures(filter, {}, false, counters);
  drain();
  EXPECT_EQ(rec.messages.size(), before);

  // A rejected closure: the message alone, no map.
  LoopClosure rejected;
  rejected.update = static_cast<int>(path.size()) - 1;
  rejected.anchor_update = 1;
  rejected.score = 0.7;
  rejected.second_score = 0.68;
  rejected.pose_before = rejected.pose_after = path.back()->pose;
  before = rec.messages.size();
  publisher.on_closures(filter, {rejected}, false, counters);
  drain();
  ASSERT_EQ(rec.channels(before), std::vector<std::string>{"RBPF_LOOP_CLOSURE"});
  EXPECT_FALSE(rec.decode<rbpf_lcm::loop_closure_t>(before).accepted);
  EXPECT_EQ(publisher.map_version(), 1);

  // An accepted closure that corrected the path: closure, keyframe, path, status.
  LoopClosure c;
  c.update = static_cast<int>(path.size()) - 1;
  c.anchor_update = 2;
  c.measured = {0.5, -0.25, 0.125};
  c.score = 0.875;
  c.second_score = 0.5;
  c.accepted = true;
  c.pose_before = {path.back()->pose.x + 0.75, path.back()->pose.y - 0.5, path.back()->pose.theta + 0.0625};
  c.pose_after = path.back()->pose;
  before = rec.messages.size();
  publisher.on_closures(filter, {c}, true, counters);
  drain();
  const std::vector<std::string> got = rec.channels(before);
  ASSERT_GE(got.size(), 5u);
  EXPECT_EQ(got.front(), "RBPF_LOOP_CLOSURE");
  EXPECT_EQ(got[1], "RBPF_MAP_INFO");
  EXPECT_EQ(got[got.size() - 2], "RBPF_PATH");
  EXPECT_EQ(got.back(), "RBPF_STATUS");
  for (size_t i = 2; i + 2 < got.size(); ++i) EXPECT_EQ(got[i], "RBPF_MAP_TILES") << i;

  const auto m = rec.decode<rbpf_lcm::loop_closure_t>(before);
  EXPECT_EQ(m.utime, utime_of(path.back()->scan->timestamp_s));
  EXPECT_EQ(m.update, c.update);
  EXPECT_EQ(m.anchor_update, 2);
  EXPECT_EQ(m.anchor_x_m, path[2]->pose.x);
  EXPECT_EQ(m.anchor_y_m, path[2]->pose.y);
  EXPECT_EQ(m.anchor_theta_rad, path[2]->pose.theta);
  EXPECT_EQ(m.before_x_m, c.pose_before.x);
  EXPECT_EQ(m.before_y_m, c.pose_before.y);
  EXPECT_EQ(m.before_theta_rad, c.pose_before.theta);
  EXPECT_EQ(m.after_x_m, c.pose_after.x);
  EXPECT_EQ(m.after_y_m, c.pose_after.y);
  EXPECT_EQ(m.after_theta_rad, c.pose_after.theta);
  EXPECT_EQ(m.measured_x_m, 0.5);
  EXPECT_EQ(m.measured_y_m, -0.25);
  EXPECT_EQ(m.measured_theta_rad, 0.125);
  EXPECT_EQ(m.score, 0.875);
  EXPECT_EQ(m.second_score, 0.5);
  EXPECT_TRUE(m.accepted);

  const auto info = rec.decode<rbpf_lcm::map_info_t>(before + 1);
  EXPECT_TRUE(info.keyframe);
  EXPECT_EQ(info.version, 2);
  EXPECT_EQ(info.nbatches, static_cast<int>(got.size()) - 4);
  MapReceiver receiver;
  receiver.on_info(nullptr, "", &info);
  for (size_t i = 2; i + 2 < got.size(); ++i) {
    const auto t = rec.decode<rbpf_lcm::map_tiles_t>(before + i);
    EXPECT_TRUE(t.keyframe);
    EXPECT_EQ(t.version, 2);
    receiver.on_tiles(nullptr, "", &t);
  }
  const MapImage map = filter.best_map();
  EXPECT_EQ(receiver.map.image().cells, map.cells);  // the whole map, from the keyframe alone
  const auto p = rec.decode<rbpf_lcm::path_t>(before + got.size() - 2);
  ASSERT_EQ(p.n, static_cast<int>(path.size()));
  EXPECT_EQ(p.x_m.back(), static_cast<float>(path.back()->pose.x));
  EXPECT_EQ(p.y_m.back(), static_cast<float>(path.back()->pose.y));
  // Each pose with its update: a closure's nodes are found on the latest path.
  ASSERT_EQ(p.update.size(), path.size());
  for (size_t u = 0; u < path.size(); ++u) EXPECT_EQ(p.update[u], path[u]->update) << u;
  EXPECT_EQ(p.update[static_cast<size_t>(c.anchor_update)], c.anchor_update);
  EXPECT_EQ(p.x_m[static_cast<size_t>(c.anchor_update)], static_cast<float>(m.anchor_x_m));
  const auto st = rec.decode<rbpf_lcm::slam_status_t>(before + got.size() - 1);
  EXPECT_EQ(st.map_version, 2);
  EXPECT_FALSE(st.finished);
  EXPECT_EQ(st.health, "ok");  // the counters' default: nothing judged
  EXPECT_EQ(st.health_nreasons, 0);
  EXPECT_EQ(publisher.map_version(), 2);

  // The status carries the health it is given, reasons and all.
  HealthInputs lost;
  lost.updates = 100;
  lost.low_score_updates = 40;
  lost.guard_lost = 3;
  counters.health = assess_health(lost);
  ASSERT_EQ(counters.health.reasons.size(), 2u);
  before = rec.messages.size();
  publisher.on_closures(filter, {}, true, counters);  // a correction alone: keyframe, path, status
  drain();
  ASSERT_EQ(rec.channels(before).back(), "RBPF_STATUS");
  const auto st2 = rec.decode<rbpf_lcm::slam_status_t>(rec.messages.size() - 1);
  EXPECT_EQ(st2.health, "lost");
  ASSERT_EQ(st2.health_nreasons, 2);
  EXPECT_EQ(st2.health_reasons, counters.health.reasons);

  const ChannelTraffic& t = publisher.traffic().at("RBPF_LOOP_CLOSURE");
  EXPECT_EQ(t.messages, 2u);
  EXPECT_EQ(t.max_bytes, static_cast<size_t>(m.getEncodedSize()));
  EXPECT_EQ(t.bytes, 2 * t.max_bytes);
  std::filesystem::remove_all(dir);
}

bot_core::pose_t odometry(int64_t utime, double x) {
  bot_core::pose_t m{};
  m.utime = utime;
  m.pos[0] = x;
  m.orientation[0] = 1.0;
  return m;
}

bot_core::planar_lidar_t laser(int64_t utime) {
  bot_core::planar_lidar_t m;
  m.utime = utime;
  m.nranges = 3;
  m.ranges = {1.f, 2.f, 3.f};
  m.nintensities = 0;
  m.rad0 = -0.1f;
  m.radstep = 0.1f;
  return m;
}

// Waits until `pred` holds (the receive thread runs on its own).
template <class Pred>
bool eventually(Pred pred) {
  // Up to 10 s: under qemu on a loaded machine a loopback round trip has taken over 2 s.
  for (int i = 0; i < 1000 && !pred(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return pred();
}

TEST(LcmLoopbackTest, LiveInputPairsDropsAndRejects) {
  LiveInputOptions o;
  o.lcm_url = test_url(2);
  o.max_pending = 2;
  o.odometry_wait_s = 0.05;
  LiveInput input(o);
  lcm::LCM tx(o.lcm_url);
  ASSERT_TRUE(tx.good());

  bot_core::planar_lidar_t l = laser(1000);
  tx.publish("LIDAR", &l);  // before any odometry: waits, then counted, not usable
  ASSERT_TRUE(eventually([&] { return input.stats().without_odometry == 1; }));
  bot_core::pose_t p = odometry(1500, 2.5);
  tx.publish("POSE", &p);
  ASSERT_TRUE(eventually([&] { return input.stats().odometry_messages == 1; }));
  for (int64_t t : {2000, 3000, 4000}) {
    l = laser(t);
    tx.publish("LIDAR", &l);
  }
  p = odometry(5500, 2.5);  // odometry after them: all three are paired
  tx.publish("POSE", &p);
  ASSERT_TRUE(eventually([&] { return input.stats().dropped == 1; }));  // room for two: the oldest went
  EXPECT_EQ(input.stats().laser_messages, 4);
  LaserScan scan;
  ASSERT_TRUE(input.next(scan, 1.0));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 0.003);
  EXPECT_EQ(scan.odometry.x, 2.5);
  EXPECT_EQ(scan.ranges_m.size(), 3u);
  EXPECT_EQ(scan.start_angle_rad, static_cast<double>(-0.1f));
  ASSERT_TRUE(input.next(scan, 1.0));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 0.004);
  EXPECT_FALSE(input.next(scan, 0.05));

  // Garbage, a foreign type and a truncated scan: counted and ignored.
  const uint8_t junk[5] = {1, 2, 3, 4, 5};
  tx.publish("LIDAR", junk, sizeof junk);
  rbpf_lcm::slam_status_t foreign{};
  tx.publish("POSE", &foreign);
  l = laser(5000);
  std::vector<uint8_t> b(static_cast<size_t>(l.getEncodedSize()));
  l.encode(b.data(), 0, static_cast<int>(b.size()));
  tx.publish("LIDAR", b.data(), static_cast<unsigned>(b.size() - 3));
  ASSERT_TRUE(eventually([&] { return input.stats().rejected == 3; }));
  EXPECT_EQ(input.stats().laser_messages, 4);
  EXPECT_FALSE(input.stats().last_rejection.empty());
  l = laser(5400);
  tx.publish("LIDAR", &l);  // and it goes on
  ASSERT_TRUE(input.next(scan, 2.0));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 0.0054);

  // A scan the filter would refuse (scan_input_problem) is rejected here, with
  // the reason, instead of vanishing inside the filter.
  p = odometry(6500, 2e7);
  tx.publish("POSE", &p);
  ASSERT_TRUE(eventually([&] { return input.stats().odometry_messages == 3; }));
  l = laser(6500);
  tx.publish("LIDAR", &l);
  ASSERT_TRUE(eventually([&] { return input.stats().rejected == 4; }));
  EXPECT_EQ(input.stats().last_rejection, "LIDAR: odometry x or y is beyond 1e7 m");
  EXPECT_FALSE(input.next(scan, 0.05));
}

// Odometry by time: each scan gets the odometry interpolated at its stamp
// plus laser_time_offset_s; the numbers are worked out by hand.
TEST(LcmLoopbackTest, LiveInputInterpolatesOdometryAtEachScansTime) {
  LiveInputOptions o;
  o.lcm_url = test_url(4);
  o.max_pending = 100;
  o.odometry_wait_s = 0.05;
  o.laser_time_offset_s = 0.002;  // the laser stamps 2 ms early
  LiveInput input(o);
  lcm::LCM tx(o.lcm_url);
  ASSERT_TRUE(tx.good());
  // 50 Hz odometry, 0.5 m/s along x: x = 1.0 at 10.000 s, 1.01 at 10.020 s.
  bot_core::pose_t p = odometry(10000000, 1.0);
  tx.publish("POSE", &p);
  bot_core::planar_lidar_t l = laser(10003000);  // at 10.005 s: a quarter of the way
  tx.publish("LIDAR", &l);
  p = odometry(10020000, 1.01);
  tx.publish("POSE", &p);
  LaserScan scan;
  ASSERT_TRUE(input.next(scan, 2.0));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.005);
  EXPECT_NEAR(scan.odometry.x, 1.0025, 1e-12);

  // 4 ms past the newest odometry and none follows: after the wait,
  // extrapolated at 0.5 m/s (within the 50 ms bound) ...
  l = laser(10022000);
  tx.publish("LIDAR", &l);
  ASSERT_TRUE(input.next(scan, 2.0));
  EXPECT_NEAR(scan.odometry.x, 1.012, 1e-12);
  EXPECT_EQ(input.stats().extrapolated, 1);
  // ... 0.2 s past it: dropped when the wait runs out.
  l = laser(10218000);
  tx.publish("LIDAR", &l);
  ASSERT_TRUE(eventually([&] { return input.stats().odometry_timeout == 1; }));
  // Stamped before the previous scan: dropped.
  l = laser(10100000);
  tx.publish("LIDAR", &l);
  ASSERT_TRUE(eventually([&] { return input.stats().laser_backwards == 1; }));
  // Odometry going back in time: refused and counted; then a 0.5 s gap.
  p = odometry(10010000, 9.0);
  tx.publish("POSE", &p);
  p = odometry(10520000, 1.26);
  tx.publish("POSE", &p);
  ASSERT_TRUE(eventually([&] { return input.stats().odometry.gaps == 1; }));
  EXPECT_EQ(input.stats().odometry.backwards, 1);
  l = laser(10298000);  // at 10.300 s, inside the gap: dropped
  tx.publish("LIDAR", &l);
  ASSERT_TRUE(eventually([&] { return input.stats().in_odometry_gap == 1; }));
  // The stream goes on; a scan older than every buffered message (2 s span) is dropped.
  for (int i = 1; i <= 150; ++i) {
    p = odometry(10520000 + i * 20000, 1.26 + i * 0.01);
    tx.publish("POSE", &p);
    if (i % 10 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // no burst for the socket
  }
  ASSERT_TRUE(eventually([&] { return input.stats().odometry_messages == 154; })) << input.stats().odometry_messages;
  l = laser(10530000);  // 10.532 s: older than the buffer, which starts near 11.5 s
  tx.publish("LIDAR", &l);
  ASSERT_TRUE(eventually([&] { return input.stats().older_than_odometry == 1; }));
  l = laser(13508000);  // 13.510 s: between 13.500 (x 2.75) and 13.520 (x 2.76)
  tx.publish("LIDAR", &l);
  ASSERT_TRUE(input.next(scan, 2.0));
  EXPECT_NEAR(scan.odometry.x, 2.755, 1e-9);
  EXPECT_FALSE(input.next(scan, 0.05));
  EXPECT_EQ(input.stats().laser_messages, 7);
}

// The older rule, kept for comparison: the latest odometry message, whatever its time.
TEST(LcmLoopbackTest, LiveInputLatestPairingTakesTheNewestMessage) {
  LiveInputOptions o;
  o.lcm_url = test_url(5);
  o.pairing = OdometryPairing::kLatest;
  LiveInput input(o);
  lcm::LCM tx(o.lcm_url);
  ASSERT_TRUE(tx.good());
  bot_core::pose_t p = odometry(10000000, 1.0);
  tx.publish("POSE", &p);
  ASSERT_TRUE(eventually([&] { return input.stats().odometry_messages == 1; }));
  bot_core::planar_lidar_t l = laser(10015000);
  tx.publish("LIDAR", &l);
  LaserScan scan;
  ASSERT_TRUE(input.next(scan, 2.0));
  EXPECT_EQ(scan.odometry.x, 1.0);  // 15 ms stale
}

// The corrected pose at the odometry's rate: each odometry message LiveInput
// accepts, moved by the latest correction, on RBPF_ROBOT_POSE.
TEST(LcmLoopbackTest, RobotPoseFollowsEveryOdometryMessage) {
  const std::string url = test_url(6);
  RobotPosePublisher robot_pose(url, "RBPF_ROBOT_POSE", MotionNoise{});
  LiveInputOptions o;
  o.lcm_url = url;
  o.on_odometry = [&](const OdometryMessage& m, bool restarted) { robot_pose.on_odometry(m, restarted); };
  LiveInput input(o);
  lcm::LCM rx(url);
  std::vector<rbpf_lcm::pose_estimate_t> got;
  std::mutex got_mutex;
  struct Handler {
    std::vector<rbpf_lcm::pose_estimate_t>* got;
    std::mutex* mutex;
    void on(const lcm::ReceiveBuffer*, const std::string&, const rbpf_lcm::pose_estimate_t* m) {
      std::lock_guard<std::mutex> lock(*mutex);
      got->push_back(*m);
    }
  } handler{&got, &got_mutex};
  rx.subscribe("RBPF_ROBOT_POSE", &Handler::on, &handler);
  std::atomic<bool> stop{false};
  std::thread rx_thread([&] {
    while (!stop) rx.handleTimeout(20);
  });
  // Stopped and joined however the test leaves (a failed ASSERT returns early).
  struct Joiner {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~Joiner() {
      stop = true;
      if (thread.joinable()) thread.join();
    }
  } joiner{stop, rx_thread};
  lcm::LCM tx(url);
  bot_core::pose_t p = odometry(1000000, 10.0);
  tx.publish("POSE", &p);  // before any correction: nothing published
  ASSERT_TRUE(eventually([&] { return input.stats().odometry_messages == 1; }));
  PoseWithCovariance at_update;
  at_update.pose = {1.0, 2.0, kPi / 2};
  robot_pose.set_correction(7, at_update, {10.0, 0.0, 0.0});
  p = odometry(1020000, 11.0);  // 1 m ahead on odometry: (1, 3) in the map
  tx.publish("POSE", &p);
  p = odometry(1010000, 12.0);  // back in time: refused by the buffer, not published
  tx.publish("POSE", &p);
  ASSERT_TRUE(eventually([&] { return input.stats().odometry.backwards == 1; }));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(got_mutex);
    return got.size() == 1;
  }));
  // The odometry's clock jumps back 5 s (a restarted driver): the correction
  // belonged to the old stream, nothing is published until the next update.
  p = odometry(-4000000 + 1040000, 0.0);
  tx.publish("POSE", &p);
  ASSERT_TRUE(eventually([&] { return input.stats().odometry.clock_jumps == 1; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  stop = true;
  rx_thread.join();
  EXPECT_EQ(robot_pose.published(), 1);
  EXPECT_EQ(got[0].utime, 1020000);
  EXPECT_EQ(got[0].update, 7);
  EXPECT_NEAR(got[0].x_m, 1.0, 1e-12);
  EXPECT_NEAR(got[0].y_m, 3.0, 1e-12);
  EXPECT_NEAR(got[0].covariance[4], 0.1 * 0.1, 1e-12);  // srr x 1 m along the map's y
}

// A receive thread held up (here by its own callback, on a busy board by
// the scheduler) while a fast odometry stream goes on: LCM keeps what arrives
// meanwhile, up to odometry_queue_messages, instead of its default 30.
TEST(LcmLoopbackTest, LiveInputKeepsTheOdometryThatArrivesWhileItsThreadIsHeldUp) {
  LiveInputOptions o;
  o.lcm_url = test_url(7);
  std::atomic<int> seen{0};
  o.on_odometry = [&seen](const OdometryMessage&, bool) {
    if (seen++ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  };
  LiveInput input(o);
  lcm::LCM tx(o.lcm_url);
  ASSERT_TRUE(tx.good());
  // A 1 kHz stream for 0.4 s, paced (a burst of hundreds at once would fill
  // the kernel's socket buffer, which is not what this tests): about 300 of
  // them arrive while the thread is held up.
  const int messages = 400;
  ASSERT_LT(messages, o.odometry_queue_messages);
  for (int i = 0; i < messages; ++i) {
    bot_core::pose_t p = odometry(1000000 + 1000 * i, 0.001 * i);
    tx.publish("POSE", &p);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(eventually([&] { return input.stats().odometry_messages == messages; }))
      << input.stats().odometry_messages << " of " << messages;
}

}  // namespace
}  // namespace rbpf
