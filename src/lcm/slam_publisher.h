// SlamPublisher: streams what the filter knows over LCM, so a laptop can
// watch the map grow (tools/user/rbpf-monitor).
//
// Channels (prefix PublishOptions::channel_prefix, "RBPF_" by default):
//   POSE       rbpf_lcm.pose_estimate_t   after every filter update
//   PARTICLES  rbpf_lcm.particle_cloud_t  after every filter update
//   STATUS     rbpf_lcm.slam_status_t     after every filter update, and at the end;
//                                         with the run's health (NodeCounters::health)
//   MAP_INFO   rbpf_lcm.map_info_t        every map_every_updates updates, then
//   MAP_TILES  rbpf_lcm.map_tiles_t       that version's tiles: the changed ones, or
//                                         all of them every keyframe_every_maps maps
//   PATH       rbpf_lcm.path_t            with every map version; each pose with its
//                                         update number, so that a closure's nodes
//                                         are drawn where the latest path has them
//   LOOP_CLOSURE rbpf_lcm.loop_closure_t  each closure the back-end found (accepted
//                                         or rejected), after that update's status;
//                                         after a correction (the path moved, the
//                                         map was rebuilt) a map keyframe, its PATH
//                                         and a STATUS follow, whatever
//                                         map_every_updates says
// The last map of a run is a keyframe of the map that `map.pgm` holds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/backend/loop_closer.h"
#include "core/map/map_image.h"
#include "core/filter/particle_filter.h"
#include "core/health.h"
#include "lcm/map_tiler.h"

namespace lcm {
class LCM;
}

namespace rbpf {

struct PublishOptions {
  std::string lcm_url;  // "" : $LCM_DEFAULT_URL, else LCM's udpm://239.255.76.67:7667?ttl=0
  std::string channel_prefix = "RBPF_";
  int map_every_updates = 10;
  int keyframe_every_maps = 10;   // the first map is a keyframe too
  int tile_size_cells = 64;       // 3.2 m at 5 cm
  int max_particles_sent = 1000;
  int max_path_poses = 10000;
  size_t max_batch_bytes = 48 * 1024;  // one UDP datagram, not fragmented
};

// Counters of the node around the filter, for the status message.
struct NodeCounters {
  int64_t scans_received = 0;
  int64_t scans_dropped = 0;
  int64_t messages_rejected = 0;
  int64_t scans_without_odometry = 0;  // live's odometry pairing (see slam_status_t)
  int64_t time_backwards = 0;
  int64_t odometry_gaps = 0;
  int64_t clock_jumps = 0;
  bool time_offset_fitted = false;
  double laser_time_offset_fit_s = 0.0;
  int64_t rss_bytes = 0;
  std::string source;
  HealthReport health;  // the run's health so far (MappingSession)
};

struct ChannelTraffic {
  size_t messages = 0;
  size_t bytes = 0;      // encoded payload, without LCM's UDP headers
  size_t max_bytes = 0;  // the largest message
};

class SlamPublisher {
 public:
  // Throws std::runtime_error when LCM cannot start on the URL.
  explicit SlamPublisher(const PublishOptions& options);
  ~SlamPublisher();
  SlamPublisher(const SlamPublisher&) = delete;
  SlamPublisher& operator=(const SlamPublisher&) = delete;

  // After a filter update: pose, particles, status, and a map when one is due.
  void on_update(const ParticleFilter& filter, const NodeCounters& counters);
  // After on_update() for the same update: each of `closures` (what
  // SlamPipeline::take_new_closures() returned) on LOOP_CLOSURE, with the
  // anchor's pose from the best particle's path; then, when `corrected`
  // (SlamPipeline::corrected()), the corrected map as a keyframe, the
  // corrected path, and a status naming that map version. Nothing when there
  // is neither.
  void on_closures(const ParticleFilter& filter, const std::vector<LoopClosure>& closures, bool corrected,
                   const NodeCounters& counters);
  // At the end of a run: `final_map` as a keyframe, the path, and a status
  // with finished = true.
  void finish(const ParticleFilter& filter, const MapImage& final_map, const NodeCounters& counters);

  const std::map<std::string, ChannelTraffic>& traffic() const { return traffic_; }
  int map_version() const { return map_version_; }

 private:
  template <class Message>
  void publish(const std::string& channel, const Message& message);
  void publish_map(const ParticleFilter& filter, const MapImage& map, bool keyframe);
  void publish_status(const ParticleFilter& filter, const NodeCounters& counters, bool finished);
  int64_t utime_of_last_scan(const ParticleFilter& filter) const;

  PublishOptions options_;
  std::unique_ptr<lcm::LCM> lcm_;
  MapTiler tiler_;
  int map_version_ = 0;
  size_t last_update_ = 0;
  std::map<std::string, ChannelTraffic> traffic_;
  std::vector<uint8_t> buffer_;
};

}  // namespace rbpf
