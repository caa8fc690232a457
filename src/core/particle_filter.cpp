#include "core/particle_filter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_set>

#include "core/occupancy_grid.h"
#include "core/random_stream.h"
#include "core/resampler.h"
#include "core/scan_points.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace rbpf {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int resolve_threads(int requested) {
  if (requested > 0) return requested;
#ifdef _OPENMP
  return omp_get_num_procs();
#else
  return 1;
#endif
}

// Random stream ids: particles use their index; filter-wide draws use this.
constexpr uint64_t kResamplingStream = ~0ull;

ScanMatcherParams matcher_params(const SlamConfig& c) {
  ScanMatcherParams p;
  p.sigma = c.sigma;
  p.lsigma = c.lsigma;
  p.kernel_size = c.kernel_size;
  p.lstep_m = c.lstep_m;
  p.astep_rad = c.astep_rad;
  p.iterations = c.iterations;
  p.free_cell_check = c.free_cell_check;
  return p;
}

}  // namespace

ParticleFilter::ParticleFilter(const SlamConfig& config)
    : config_(config),
      threads_(resolve_threads(config.threads)),
      motion_(MotionNoise{config.srr, config.srt, config.str, config.stt}),
      matcher_(matcher_params(config)) {}

bool ParticleFilter::process(const LaserScan& scan) {
  const Clock::time_point t0 = Clock::now();
  ++stats_.scans;
  if (!initialised_) {
    auto shared = std::make_shared<const LaserScan>(scan);
    initialise(shared, make_scan_points(scan, config_));
    scans_.push_back({scan.timestamp_s, scan.odometry, update_});
    stats_.total_update_s += seconds_since(t0);
    return true;
  }

  sample_motion(scan);
  const Pose2 step = between(last_odometry_, scan.odometry);
  linear_since_update_m_ += std::hypot(step.x, step.y);
  angular_since_update_rad_ += std::fabs(step.theta);
  last_odometry_ = scan.odometry;

  if (!update_due(scan)) {
    scans_.push_back({scan.timestamp_s, scan.odometry, update_});
    return false;
  }

  ++update_;
  auto shared = std::make_shared<const LaserScan>(scan);
  const ScanPoints points = make_scan_points(scan, config_);
  match_and_weigh(points);
  resample_if_needed(shared);
  integrate(points);

  linear_since_update_m_ = 0.0;
  angular_since_update_rad_ = 0.0;
  last_update_time_s_ = scan.timestamp_s;
  ++stats_.updates;
  scans_.push_back({scan.timestamp_s, scan.odometry, update_});
  const double dt = seconds_since(t0);
  stats_.total_update_s += dt;
  stats_.max_update_s = std::max(stats_.max_update_s, dt);
  return true;
}

bool ParticleFilter::update_due(const LaserScan& scan) const {
  if (linear_since_update_m_ >= config_.linear_update_m) return true;
  if (angular_since_update_rad_ >= config_.angular_update_rad) return true;
  return config_.temporal_update_s >= 0.0 &&
         scan.timestamp_s - last_update_time_s_ > config_.temporal_update_s;
}

void ParticleFilter::initialise(const std::shared_ptr<const LaserScan>& scan,
                                const ScanPoints& points) {
  // The map frame is the odometry frame at the first scan, so maps and
  // trajectories line up with the raw odometry.
  Particle first(config_.delta_m);
  first.pose = scan->odometry;
  first.node = std::make_shared<const TrajectoryNode>(first.pose, 0, scan, nullptr);
  particles_.assign(1, first);
  integrate(points);
  // All particles start from this one and share its map tiles.
  particles_.resize(static_cast<size_t>(config_.particles), particles_.front());
  last_odometry_ = scan->odometry;
  last_update_time_s_ = scan->timestamp_s;
  initialised_ = true;
  stats_.updates = 1;
}

void ParticleFilter::sample_motion(const LaserScan& scan) {
  const Clock::time_point t0 = Clock::now();
  const int n = static_cast<int>(particles_.size());
  const uint64_t step = stats_.scans;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int i = 0; i < n; ++i) {
    RandomStream rng(config_.seed, static_cast<uint64_t>(i), step);
    Particle& p = particles_[static_cast<size_t>(i)];
    p.pose = motion_.sample(p.pose, last_odometry_, scan.odometry, rng);
  }
  stats_.phases.motion_s += seconds_since(t0);
}

void ParticleFilter::match_and_weigh(const ScanPoints& points) {
  Clock::time_point t0 = Clock::now();
  const int n = static_cast<int>(particles_.size());
  size_t unmatched = 0;
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1) reduction(+ : unmatched)
  for (int i = 0; i < n; ++i) {
    Particle& p = particles_[static_cast<size_t>(i)];
    const MatchResult m = matcher_.match(p.map, p.pose, points);
    if (m.score > config_.minimum_score)
      p.pose = m.pose;
    else
      ++unmatched;
    const double l = matcher_.score_and_likelihood(p.map, p.pose, points).log_likelihood;
    p.log_weight += l;
    p.lineage_log_likelihood += l;
  }
  stats_.unmatched += unmatched;
  stats_.phases.matching_s += seconds_since(t0);
}

void ParticleFilter::resample_if_needed(const std::shared_ptr<const LaserScan>& scan) {
  Clock::time_point t0 = Clock::now();
  const size_t n = particles_.size();
  std::vector<double> log_weights(n);
  for (size_t i = 0; i < n; ++i) {
    log_weights[i] = particles_[i].log_weight;
    particles_[i].node =
        std::make_shared<const TrajectoryNode>(particles_[i].pose, update_, scan, particles_[i].node);
  }
  const std::vector<double> w =
      normalize_log_weights(log_weights, 1.0 / (config_.ogain * static_cast<double>(n)));
  stats_.last_neff = effective_sample_size(w);
  stats_.phases.weighting_s += seconds_since(t0);

  if (stats_.last_neff >= config_.resample_threshold * static_cast<double>(n)) return;

  t0 = Clock::now();
  RandomStream rng(config_.seed, kResamplingStream, static_cast<uint64_t>(update_));
  const std::vector<int> picked = low_variance_resample(w, static_cast<int>(n), rng.uniform());
  std::vector<Particle> next(n, Particle(config_.delta_m));
  const int count = static_cast<int>(n);
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int i = 0; i < count; ++i) {
    Particle& p = next[static_cast<size_t>(i)];
    p = particles_[static_cast<size_t>(picked[static_cast<size_t>(i)])];
    p.log_weight = 0.0;
  }
  particles_.swap(next);
  next.clear();  // releases the tiles and nodes of lineages that died
  ++stats_.resamplings;
  stats_.phases.resampling_s += seconds_since(t0);
}

void ParticleFilter::integrate(const ScanPoints& points) {
  const Clock::time_point t0 = Clock::now();
  const int n = static_cast<int>(particles_.size());
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int i = 0; i < n; ++i) {
    Particle& p = particles_[static_cast<size_t>(i)];
    const Pose2 lp = compose(p.pose, points.laser_offset);
    const double c = std::cos(lp.theta), s = std::sin(lp.theta);
    for (const BeamPoint& b : points.hits)
      p.map.add_endpoint(lp.x + c * b.x - s * b.y, lp.y + s * b.x + c * b.y);
  }
  stats_.phases.map_update_s += seconds_since(t0);
}

size_t ParticleFilter::best_index() const {
  size_t best = 0;
  for (size_t i = 1; i < particles_.size(); ++i)
    if (particles_[i].lineage_log_likelihood > particles_[best].lineage_log_likelihood) best = i;
  return best;
}

std::vector<TimedPose> ParticleFilter::best_trajectory() const {
  std::vector<TimedPose> out;
  if (particles_.empty()) return out;
  const std::vector<const TrajectoryNode*> path = lineage(particles_[best_index()].node.get());
  out.reserve(scans_.size());
  // The map-from-odometry correction at update u is C_u = x_u ⊕ o_u⁻¹. A scan
  // between updates u and u+1 gets C ⊕ o, with C blended from C_u to C_{u+1}
  // in proportion to time, so the path has no jumps at updates; scans after the
  // last update use C_u alone.
  auto correction = [&](size_t u) {
    return compose(path[u]->pose, inverse(path[u]->scan->odometry));
  };
  for (const ScanRecord& r : scans_) {
    const size_t u = static_cast<size_t>(r.update);
    Pose2 t = correction(u);
    if (u + 1 < path.size()) {
      const double t0 = path[u]->scan->timestamp_s, t1 = path[u + 1]->scan->timestamp_s;
      const double f = t1 > t0 ? std::clamp((r.timestamp_s - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
      const Pose2 t_next = correction(u + 1);
      t = {t.x + f * (t_next.x - t.x), t.y + f * (t_next.y - t.y),
           normalize_angle(t.theta + f * normalize_angle(t_next.theta - t.theta))};
    }
    out.push_back({r.timestamp_s, compose(t, r.odometry)});
  }
  return out;
}

MapImage ParticleFilter::best_map() const {
  if (particles_.empty()) return render_map({}, config_);
  return render_map(lineage(particles_[best_index()].node.get()), config_);
}

FilterMemory ParticleFilter::memory() const {
  FilterMemory m;
  std::unordered_set<const void*> tiles, nodes;
  for (const Particle& p : particles_) {
    p.map.for_each_tile([&](const GridMap::Tile* t) { tiles.insert(t); });
    m.tile_index_bytes += p.map.index_bytes();
    // Walk up the lineage until reaching a node already counted.
    for (const TrajectoryNode* n = p.node.get(); n && nodes.insert(n).second; n = n->parent.get())
      continue;
  }
  m.unique_tiles = tiles.size();
  m.tile_bytes = tiles.size() * GridMap::tile_bytes();
  m.trajectory_nodes = nodes.size();
  // Each update's scan is shared by all the nodes of that update: count it once.
  std::unordered_set<const void*> scans;
  size_t scan_bytes = 0;
  for (const void* v : nodes) {
    const auto* n = static_cast<const TrajectoryNode*>(v);
    if (n->scan && scans.insert(n->scan.get()).second)
      scan_bytes += sizeof(LaserScan) + n->scan->ranges_m.capacity() * sizeof(float);
  }
  m.trajectory_bytes = nodes.size() * sizeof(TrajectoryNode) + scan_bytes;
  m.scan_record_bytes = scans_.capacity() * sizeof(ScanRecord);
  return m;
}

}  // namespace rbpf
