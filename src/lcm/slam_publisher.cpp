#include "lcm/slam_publisher.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

#include "core/odometry/corrected_odometry.h"
#include "lcm/input_decoder.h"
#include "lcm/tile_codec.h"
#include "rbpf_lcm/loop_closure_t.hpp"
#include "rbpf_lcm/map_info_t.hpp"
#include "rbpf_lcm/map_tiles_t.hpp"
#include "rbpf_lcm/particle_cloud_t.hpp"
#include "rbpf_lcm/path_t.hpp"
#include "rbpf_lcm/pose_estimate_t.hpp"
#include "rbpf_lcm/slam_status_t.hpp"

namespace rbpf {

SlamPublisher::SlamPublisher(const PublishOptions& options)
    : options_(options), lcm_(std::make_unique<lcm::LCM>(options.lcm_url)), tiler_(options.tile_size_cells) {
  if (!lcm_->good())
    throw std::runtime_error("LCM cannot start on '" +
                             (options.lcm_url.empty() ? std::string("the default URL") : options.lcm_url) +
                             "' (is the URL right, and is there a multicast route?)");
}

SlamPublisher::~SlamPublisher() = default;

template <class Message>
void SlamPublisher::publish(const std::string& channel, const Message& message) {
  const std::string full = options_.channel_prefix + channel;
  const int size = message.getEncodedSize();
  buffer_.resize(static_cast<size_t>(size));
  message.encode(buffer_.data(), 0, size);
  lcm_->publish(full, buffer_.data(), static_cast<unsigned>(size));
  ChannelTraffic& t = traffic_[full];
  ++t.messages;
  t.bytes += static_cast<size_t>(size);
  t.max_bytes = std::max(t.max_bytes, static_cast<size_t>(size));
}

int64_t SlamPublisher::utime_of_last_scan(const ParticleFilter& filter) const {
  if (filter.particles().empty()) return 0;
  const TrajectoryNode* node = filter.particles()[filter.best_index()].node.get();
  return node && node->scan ? utime_of(node->scan->timestamp_s) : 0;
}

void SlamPublisher::on_update(const ParticleFilter& filter, const NodeCounters& counters) {
  const FilterStats& s = filter.stats();
  if (s.updates == last_update_ || filter.particles().empty()) return;
  last_update_ = s.updates;
  const int64_t utime = utime_of_last_scan(filter);
  const std::vector<Particle>& ps = filter.particles();
  const std::vector<double> w = filter.weights();

  // Best pose, with the weighted spread of the set as covariance.
  const Pose2 best = ps[filter.best_index()].pose;
  const PoseCovariance cov = particle_covariance(ps, w);
  rbpf_lcm::pose_estimate_t pose;
  pose.utime = utime;
  pose.update = static_cast<int32_t>(s.updates);
  pose.x_m = best.x;
  pose.y_m = best.y;
  pose.theta_rad = best.theta;
  for (int i = 0; i < 9; ++i) pose.covariance[i] = cov[i];
  publish("POSE", pose);

  // The particle cloud, every k-th particle past the cap.
  rbpf_lcm::particle_cloud_t cloud;
  cloud.utime = utime;
  cloud.update = pose.update;
  cloud.total = static_cast<int32_t>(ps.size());
  const size_t cap = static_cast<size_t>(std::max(1, options_.max_particles_sent));
  const size_t stride = (ps.size() + cap - 1) / cap;
  for (size_t i = 0; i < ps.size(); i += stride) {
    cloud.x_m.push_back(static_cast<float>(ps[i].pose.x));
    cloud.y_m.push_back(static_cast<float>(ps[i].pose.y));
    cloud.theta_rad.push_back(static_cast<float>(ps[i].pose.theta));
    cloud.weight.push_back(static_cast<float>(w[i]));
  }
  cloud.n = static_cast<int32_t>(cloud.x_m.size());
  publish("PARTICLES", cloud);

  // Updates 1, 1 + k, 1 + 2k, ...: the first map comes with the first scan.
  if (options_.map_every_updates > 0 && (s.updates - 1) % static_cast<size_t>(options_.map_every_updates) == 0) {
    const bool keyframe = map_version_ % std::max(1, options_.keyframe_every_maps) == 0;
    publish_map(filter, filter.best_map(), keyframe);
  }
  publish_status(filter, counters, false);
}

void SlamPublisher::on_closures(const ParticleFilter& filter, const std::vector<LoopClosure>& closures,
                                bool corrected, const NodeCounters& counters) {
  if ((closures.empty() && !corrected) || filter.particles().empty()) return;
  const std::vector<const TrajectoryNode*> path = filter.best_path();
  auto node_at = [&](int update) -> const TrajectoryNode* {
    if (update < 0 || static_cast<size_t>(update) >= path.size()) return nullptr;
    const TrajectoryNode* n = path[static_cast<size_t>(update)];  // path[u]: the node of update u
    return n && n->update == update ? n : nullptr;
  };
  for (const LoopClosure& c : closures) {
    rbpf_lcm::loop_closure_t m;
    const TrajectoryNode* current = node_at(c.update);
    m.utime = current && current->scan ? utime_of(current->scan->timestamp_s) : utime_of_last_scan(filter);
    m.update = c.update;
    m.anchor_update = c.anchor_update;
    // The anchor as the path has it now; should the path lack the node, where
    // the match puts it from the current pose.
    const TrajectoryNode* anchor = node_at(c.anchor_update);
    const Pose2 a = anchor ? anchor->pose : compose(c.pose_after, inverse(c.measured));
    m.anchor_x_m = a.x;
    m.anchor_y_m = a.y;
    m.anchor_theta_rad = a.theta;
    m.before_x_m = c.pose_before.x;
    m.before_y_m = c.pose_before.y;
    m.before_theta_rad = c.pose_before.theta;
    m.after_x_m = c.pose_after.x;
    m.after_y_m = c.pose_after.y;
    m.after_theta_rad = c.pose_after.theta;
    m.measured_x_m = c.measured.x;
    m.measured_y_m = c.measured.y;
    m.measured_theta_rad = c.measured.theta;
    m.score = c.score;
    m.second_score = c.second_score;
    m.accepted = c.accepted;
    publish("LOOP_CLOSURE", m);
  }
  // The whole map moved: every tile, then (publish_map) the corrected path,
  // and a status naming the new map version.
  if (corrected) {
    publish_map(filter, filter.best_map(), true);
    publish_status(filter, counters, false);
  }
}

void SlamPublisher::finish(const ParticleFilter& filter, const MapImage& final_map, const NodeCounters& counters) {
  publish_map(filter, final_map, true);
  publish_status(filter, counters, true);
}

void SlamPublisher::publish_map(const ParticleFilter& filter, const MapImage& map, bool keyframe) {
  const int64_t utime = utime_of_last_scan(filter);
  const int32_t version = ++map_version_;
  const std::vector<MapTile> tiles = keyframe ? tiler_.keyframe(map) : tiler_.changed(map);

  // Tiles into batches of at most max_batch_bytes (a single tile may exceed
  // it only if it compresses worse than its raw size; then it goes alone).
  std::vector<rbpf_lcm::map_tiles_t> batches(1);
  size_t batch_bytes = 0;
  for (const MapTile& t : tiles) {
    rbpf_lcm::map_tile_t m;
    m.tx = t.tx;
    m.ty = t.ty;
    if (!t.all_unknown()) {
      const std::vector<uint8_t> z = compress_cells(t.cells);
      m.data.assign(z.begin(), z.end());
    }
    m.nbytes = static_cast<int32_t>(m.data.size());
    const size_t bytes = 12 + m.data.size();
    if (batch_bytes > 0 && batch_bytes + bytes > options_.max_batch_bytes) {
      batches.emplace_back();
      batch_bytes = 0;
    }
    batches.back().tiles.push_back(std::move(m));
    batch_bytes += bytes;
  }

  const MapWindow w = window_of(map);
  rbpf_lcm::map_info_t info;
  info.utime = utime;
  info.version = version;
  info.keyframe = keyframe;
  info.nbatches = static_cast<int32_t>(batches.size());
  info.tile_size = tiler_.tile_size();
  info.resolution_m = w.resolution_m;
  info.cell_ix0 = w.cell_ix0;
  info.cell_iy0 = w.cell_iy0;
  info.width = w.width;
  info.height = w.height;
  info.origin_x_m = w.origin_x_m;
  info.origin_y_m = w.origin_y_m;
  publish("MAP_INFO", info);
  for (size_t b = 0; b < batches.size(); ++b) {
    rbpf_lcm::map_tiles_t& m = batches[b];
    m.utime = utime;
    m.version = version;
    m.keyframe = keyframe;
    m.batch = static_cast<int32_t>(b);
    m.nbatches = info.nbatches;
    m.tile_size = info.tile_size;
    m.ntiles = static_cast<int32_t>(m.tiles.size());
    publish("MAP_TILES", m);
  }

  // The best particle's path at its updates, thinned to the cap.
  rbpf_lcm::path_t path;
  path.utime = utime;
  if (!filter.particles().empty()) {
    const std::vector<const TrajectoryNode*> nodes = filter.best_path();
    const size_t cap = static_cast<size_t>(std::max(2, options_.max_path_poses));
    const size_t stride = (nodes.size() + cap - 1) / cap;
    auto add = [&](const TrajectoryNode* node) {
      path.x_m.push_back(static_cast<float>(node->pose.x));
      path.y_m.push_back(static_cast<float>(node->pose.y));
      path.update.push_back(static_cast<int32_t>(node->update));
    };
    for (size_t i = 0; i < nodes.size(); i += std::max<size_t>(1, stride)) add(nodes[i]);
    if (!nodes.empty() && (nodes.size() - 1) % std::max<size_t>(1, stride) != 0) add(nodes.back());
  }
  path.n = static_cast<int32_t>(path.x_m.size());
  publish("PATH", path);
}

void SlamPublisher::publish_status(const ParticleFilter& filter, const NodeCounters& counters, bool finished) {
  const FilterStats& s = filter.stats();
  rbpf_lcm::slam_status_t st;
  st.utime = utime_of_last_scan(filter);
  st.update = static_cast<int32_t>(s.updates);
  st.scans_received = counters.scans_received;
  st.scans_processed = static_cast<int64_t>(s.scans);
  st.scans_dropped = counters.scans_dropped;
  st.messages_rejected = counters.messages_rejected;
  st.scans_without_odometry = counters.scans_without_odometry;
  st.time_backwards = counters.time_backwards;
  st.odometry_gaps = counters.odometry_gaps;
  st.clock_jumps = counters.clock_jumps;
  st.time_offset_fitted = counters.time_offset_fitted;
  st.laser_time_offset_fit_s = counters.laser_time_offset_fit_s;
  st.particles = static_cast<int32_t>(filter.particles().size());
  st.particles_requested = filter.requested_particles();
  st.update_ms = 1e3 * s.last_update_s;
  st.mean_update_ms = s.updates ? 1e3 * s.total_update_s / static_cast<double>(s.updates) : 0.0;
  st.neff = s.last_neff;
  // The latest sample of the memory trace: memory() walks every particle's map.
  st.filter_bytes = s.memory_trace.empty() ? 0 : static_cast<int64_t>(s.memory_trace.back().filter_bytes);
  st.rss_bytes = counters.rss_bytes;
  st.map_version = map_version_;
  st.finished = finished;
  st.source = counters.source;
  st.health = health_verdict_name(counters.health.verdict);
  st.health_reasons = counters.health.reasons;
  st.health_nreasons = static_cast<int32_t>(st.health_reasons.size());
  publish("STATUS", st);
}

}  // namespace rbpf
