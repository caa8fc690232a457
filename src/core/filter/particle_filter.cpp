#include "core/filter/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "core/map/occupancy_grid.h"
#include "core/common/parallel_for.h"
#include "core/common/random_stream.h"
#include "core/common/stopwatch.h"
#include "core/filter/resampler.h"
#include "core/map/scan_points.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace rbpf {
namespace {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
#ifdef _OPENMP
  return omp_get_num_procs();
#else
  return 1;
#endif
}

// A parallel region costs a few microseconds to start, and on a loaded
// machine a thread that was descheduled makes the others wait for it. Steps
// whose work per particle is tiny run in parallel only when there are enough
// particles to pay for that: sampling a pose costs far less than starting a
// region, copying a particle or writing a scan into its map about as much;
// matching, the bulk of an update, always runs in parallel.
// Results do not depend on it: each particle's work is the same either way.
constexpr int kParallelMotionMin = 512;
constexpr int kParallelCopyMin = 64;

// Random stream ids: particles use their index; filter-wide draws use this.
constexpr uint64_t kResamplingStream = ~0ull;
constexpr uint64_t kProposalStream = 1ull << 40;  // + particle index


}  // namespace

ParticleFilter::ParticleFilter(const ParticleFilterOptions& config)
    : config_(config),
      threads_(resolve_threads(config.threads)),
      motion_(config),
      matcher_(config),
      guard_(config, config, config),
      proposal_(config),
      budget_(config.memory_budget_bytes, config.particles),
      target_particles_(config.particles) {}

bool ParticleFilter::process(const LaserScan& input) {
  if (failed_)
    throw std::logic_error("ParticleFilter::process: an earlier update threw; the filter is read-only now");
  failed_ = true;  // until this scan is done
  const bool updated = process_scan(input);
  failed_ = false;
  return updated;
}

void ParticleFilter::keep_only_best() noexcept {
  if (particles_.size() <= 1) return;
  // No copy (a map's copy allocates its block index): it runs where memory ran out.
  static_assert(std::is_nothrow_move_constructible_v<Particle> && std::is_nothrow_move_assignable_v<Particle>);
  const size_t best = best_index();
  if (best != 0) std::swap(particles_.front(), particles_[best]);
  particles_.erase(particles_.begin() + 1, particles_.end());
  target_particles_ = 1;
}

bool ParticleFilter::process_scan(const LaserScan& input) {
  const Stopwatch watch;
  if (scan_input_problem(input) != nullptr) {
    ++stats_.rejected_invalid;
    return false;
  }
  // Logs of real robots carry timestamp jitter (their times can go back): a
  // scan older than the previous one is counted and processed in arrival
  // order; only the temporal update policy looks at time.
  if (initialised_ && input.timestamp_s < scans_.back().timestamp_s) ++stats_.time_backwards;
  ++stats_.scans;
  // The filter works in continuous odometry: raw odometry composed with the
  // correction of every jump seen so far.
  Pose2 odometry = compose(odometry_correction_, input.odometry);
  if (initialised_ && std::hypot(odometry.x - last_odometry_.x, odometry.y - last_odometry_.y) >
                          config_.max_odometry_jump_m) {
    // Not a motion but a discontinuity (odometry reset, log splice): take it
    // as no motion at all.
    ++stats_.odometry_jumps;
    odometry_correction_ = compose(last_odometry_, inverse(input.odometry));
    odometry = last_odometry_;
  }
  auto keep = [&] {  // the scan as the trajectory tree keeps it
    auto copy = std::make_shared<LaserScan>(input);
    copy->odometry = odometry;
    memory_.add_kept_scan(*copy);
    return std::shared_ptr<const LaserScan>(std::move(copy));
  };

  if (!initialised_) {
    const auto shared = keep();
    const ScanPoints points = make_scan_points(*shared, config_, config_);
    stats_.beams_hit += points.hits.size();
    initialise(shared, points);
    scans_.push_back({input.timestamp_s, odometry, update_});
    stats_.total_update_s += watch.seconds();
    return true;
  }

  if (config_.sample_every_scan) sample_motion(last_odometry_, odometry);
  const Pose2 step = between(last_odometry_, odometry);
  linear_since_update_m_ += std::hypot(step.x, step.y);
  angular_since_update_rad_ += std::fabs(step.theta);
  last_odometry_ = odometry;

  if (!update_due(input)) {
    scans_.push_back({input.timestamp_s, odometry, update_});
    return false;
  }

  if (!config_.sample_every_scan) sample_motion(update_odometry_, odometry);
  update_odometry_ = odometry;
  ++update_;
  const auto shared = keep();
  const ScanPoints points = make_scan_points(*shared, config_, config_);
  stats_.beams_hit += points.hits.size();
  const double since_s = input.timestamp_s - last_update_time_s_;
  match_and_weigh(points, since_s > 0.0 ? angular_since_update_rad_ / since_s : 0.0);
  resample_if_needed(shared);
  integrate(points);

  linear_since_update_m_ = 0.0;
  angular_since_update_rad_ = 0.0;
  last_update_time_s_ = input.timestamp_s;
  ++stats_.updates;
  scans_.push_back({input.timestamp_s, odometry, update_});
  account_memory();
  const double dt = watch.seconds();
  stats_.total_update_s += dt;
  stats_.max_update_s = std::max(stats_.max_update_s, dt);
  stats_.last_update_s = dt;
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
  Particle first(config_.delta_m, memory_.tiles(), memory_.blocks());
  first.pose = scan->odometry;
  first.node = allocate_counted<TrajectoryNode>(memory_.nodes(), first.pose, 0, scan, nullptr);
  particles_.assign(1, first);
  integrate(points);
  // All particles start from this one and share its map tiles.
  particles_.resize(static_cast<size_t>(config_.particles), particles_.front());
  last_odometry_ = scan->odometry;
  update_odometry_ = scan->odometry;
  last_update_time_s_ = scan->timestamp_s;
  initialised_ = true;
  stats_.updates = 1;
  // The first update's growth is measured from here, not from nothing.
  if (budget_.enabled()) budget_.set_baseline(memory().total_bytes());
}

void ParticleFilter::sample_motion(const Pose2& odom_from, const Pose2& odom_to) {
  const Stopwatch watch;
  const int n = static_cast<int>(particles_.size());
  const uint64_t step = stats_.scans;
  parallel_for(n, threads_, n >= kParallelMotionMin, Schedule::kStatic, [&](int i) {
    RandomStream rng(config_.seed, static_cast<uint64_t>(i), step);
    Particle& p = particles_[static_cast<size_t>(i)];
    p.pose = motion_.sample(p.pose, odom_from, odom_to, rng);
  });
  stats_.phases.motion_s += watch.seconds();
}

void ParticleFilter::match_and_weigh(const ScanPoints& points, double turn_rate_rad_s) {
  const Stopwatch watch;
  const int n = static_cast<int>(particles_.size());
  // Each particle's outcome goes to its own slot and is applied once every
  // match is done: if one throws (out of memory), no particle has been moved
  // or weighted by this scan.
  struct Outcome {
    MatchResult match;
    Pose2 pose;
    double log_likelihood = 0.0;
    bool matched = false;
    bool guarded = false;  // took the guard's pose
  };
  std::vector<Outcome> outcomes(static_cast<size_t>(n));
  parallel_for(n, threads_, true, Schedule::kDynamic, [&](int i) {
    const Particle& p = particles_[static_cast<size_t>(i)];
    outcomes[static_cast<size_t>(i)].match =
        config_.match_from_odometry ? matcher_.match_best_of(p.map, {p.pose, odometry_prediction(p)}, points)
                                    : matcher_.match(p.map, p.pose, points);
  });
  // The guard looks at the filter as a whole: one particle's climb failing is
  // a motion sample in the tail, which its weight takes care of; the best one
  // failing is the odometry leaving every particle outside the basin.
  double best_score = 0.0;
  for (const Outcome& o : outcomes) best_score = std::max(best_score, o.match.score);
  const bool guard_due = guard_.due(TrackingGuard::score_fraction(best_score, points), turn_rate_rad_s);
  bool guard_lost = false;
  if (guard_due) {
    std::vector<MatchResult> searched(static_cast<size_t>(n));
    parallel_for(n, threads_, true, Schedule::kDynamic, [&](int i) {
      const Particle& p = particles_[static_cast<size_t>(i)];
      searched[static_cast<size_t>(i)] = guard_.search(matcher_, p.map, odometry_prediction(p), points);
    });
    double best_searched = 0.0;
    for (const MatchResult& m : searched) best_searched = std::max(best_searched, m.score);
    guard_lost = guard_.beats(best_score, best_searched);
    for (size_t i = 0; i < outcomes.size(); ++i) {
      Outcome& o = outcomes[i];
      if (guard_lost && guard_.beats(o.match.score, searched[i].score)) {
        o.guarded = true;
        o.match = searched[i];
      }
    }
  }
  parallel_for(n, threads_, true, Schedule::kDynamic, [&](int i) {
    const Particle& p = particles_[static_cast<size_t>(i)];
    Outcome& o = outcomes[static_cast<size_t>(i)];
    const MatchResult& m = o.match;
    o.matched = m.score > config_.minimum_score;
    o.pose = o.matched ? m.pose : p.pose;
    // Where the match failed there is no mode to sample around: the particle
    // keeps its motion sample and is weighted by the plain likelihood. That
    // likelihood is the same at every pose then (no beam matched), so η, its
    // integral over the motion prior, is the same constant; the sum of K
    // samples that approximates η elsewhere is on a scale up to log K higher,
    // a bias that the weight gain 1 / (ogain ogain_particles) shrinks to < 0.04 at the defaults.
    if (config_.improved_proposal && o.matched) {
      const Proposal q = gaussian_proposal(matcher_, p.map, o.pose, motion_prior(p), points,
                                           proposal_);
      RandomStream rng(config_.seed, kProposalStream + static_cast<uint64_t>(i), stats_.scans);
      o.pose = draw_from(q, rng);
      o.log_likelihood = q.log_eta;
    } else {
      o.log_likelihood = matcher_.score_and_likelihood(p.map, o.pose, points).log_likelihood;
    }
  });
  for (size_t i = 0; i < outcomes.size(); ++i) {
    Particle& p = particles_[i];
    const Outcome& o = outcomes[i];
    p.pose = o.pose;
    p.log_weight += o.log_likelihood;
    p.lineage_log_likelihood += o.log_likelihood;
    if (!o.matched) ++stats_.unmatched;
    stats_.score_evaluations += static_cast<size_t>(o.match.evaluations);
    stats_.guard_particles_moved += o.guarded;
  }
  stats_.guard_searches += guard_due;
  stats_.guard_lost += guard_lost;
  stats_.particle_updates += outcomes.size();
  // The health signal's count (read only): the update's best match, after the
  // guard, against the typical score before this update.
  double best_final = 0.0;
  for (const Outcome& o : outcomes) best_final = std::max(best_final, o.match.score);
  if (!points.matched.empty() &&
      typical_score_.below(TrackingGuard::score_fraction(best_final, points), kLowScoreRatio))
    ++stats_.low_score_updates;
  if (!outcomes.empty()) {  // the typical score: the heaviest particle's (the first of equals)
    size_t best = 0;
    for (size_t i = 1; i < particles_.size(); ++i)
      if (particles_[i].log_weight > particles_[best].log_weight) best = i;
    const double best_fraction = TrackingGuard::score_fraction(outcomes[best].match.score, points);
    typical_score_.observe(best_fraction);
    if (guard_.enabled()) guard_.observe(best_fraction);
  }
  stats_.phases.matching_s += watch.seconds();
}

Pose2 ParticleFilter::odometry_prediction(const Particle& p) const {
  // x_{t-1} ⊕ u_t with x_{t-1} the particle's pose at its last update.
  return compose(p.node->pose, between(p.node->scan->odometry, last_odometry_));
}

MotionPrior ParticleFilter::motion_prior(const Particle& p) const {
  // p(x_t | x_{t-1}, u_t), centred on odometry_prediction(p).
  const Pose2 u = between(p.node->scan->odometry, last_odometry_);
  MotionPrior prior;
  prior.mean = odometry_prediction(p);
  const MotionSigma sd = motion_.sigma(u);
  prior.sigma = {std::max(sd.x, config_.llsamplestep), std::max(sd.y, config_.llsamplestep),
                 std::max(sd.theta, config_.lasamplestep)};
  return prior;
}

void ParticleFilter::resample_if_needed(const std::shared_ptr<const LaserScan>& scan) {
  Stopwatch watch;
  const size_t n = particles_.size();
  {  // every particle gets this update's node, or (out of memory) none does
    std::vector<std::shared_ptr<const TrajectoryNode>> nodes(n);
    for (size_t i = 0; i < n; ++i)
      nodes[i] = allocate_counted<TrajectoryNode>(memory_.nodes(), particles_[i].pose, update_, scan,
                                                  particles_[i].node);
    for (size_t i = 0; i < n; ++i) particles_[i].node = std::move(nodes[i]);
  }
  const std::vector<double> w = weights();
  stats_.last_neff = effective_sample_size(w);
  stats_.phases.weighting_s += watch.seconds();

  // Lowering the count for the budget cannot wait; raising it waits for a
  // resampling the weights ask for.
  const bool shrink = static_cast<size_t>(target_particles_) < n;
  if (!shrink && stats_.last_neff >= config_.resample_threshold * static_cast<double>(n)) return;

  watch.restart();
  const int count = target_particles_;
  RandomStream rng(config_.seed, kResamplingStream, static_cast<uint64_t>(update_));
  const std::vector<int> picked = low_variance_resample(w, count, rng.uniform());
  std::vector<Particle> next(static_cast<size_t>(count),
                             Particle(config_.delta_m, memory_.tiles(), memory_.blocks()));
  parallel_for(count, threads_, count >= kParallelCopyMin, Schedule::kStatic, [&](int i) {
    Particle& p = next[static_cast<size_t>(i)];
    p = particles_[static_cast<size_t>(picked[static_cast<size_t>(i)])];
    p.log_weight = 0.0;
  });
  if (static_cast<size_t>(count) != n)
    stats_.particle_changes.push_back(
        {update_, static_cast<int>(n), count, memory().total_bytes()});
  particles_.swap(next);
  next.clear();  // releases the tiles and nodes of lineages that died
  ++stats_.resamplings;
  stats_.phases.resampling_s += watch.seconds();
}

void ParticleFilter::integrate(const ScanPoints& points) {
  const Stopwatch watch;
  const int n = static_cast<int>(particles_.size());
  parallel_for(n, threads_, n >= kParallelCopyMin, Schedule::kStatic, [&](int i) {
    Particle& p = particles_[static_cast<size_t>(i)];
    add_hits(points, p.pose, &p.map);
  });
  stats_.phases.map_update_s += watch.seconds();
}

void ParticleFilter::rebase(const std::vector<Pose2>& path_poses) {
  if (failed_) throw std::logic_error("ParticleFilter::rebase: an earlier update threw; the filter is read-only now");
  if (particles_.empty()) return;
  const std::vector<const TrajectoryNode*> path = best_path();
  if (path_poses.size() != path.size())
    throw std::invalid_argument("ParticleFilter::rebase: one pose per update of the best path is needed");
  failed_ = true;  // until the particles are rebuilt
  const Stopwatch watch;
  // The corrected past, shared by every particle from now on.
  std::shared_ptr<const TrajectoryNode> past;
  GridMap map(config_.delta_m, memory_.tiles(), memory_.blocks());
  for (size_t u = 0; u + 1 < path.size(); ++u)
    past = allocate_counted<TrajectoryNode>(memory_.nodes(), path_poses[u], path[u]->update, path[u]->scan,
                                            past);
  for (size_t u = 0; u < path.size(); ++u) add_hits(make_scan_points(*path[u]->scan, config_, config_), path_poses[u], &map);
  const Pose2 correction = compose(path_poses.back(), inverse(path.back()->pose));
  std::vector<std::shared_ptr<const TrajectoryNode>> nodes(particles_.size());
  for (size_t i = 0; i < particles_.size(); ++i) {
    const TrajectoryNode& leaf = *particles_[i].node;
    nodes[i] = allocate_counted<TrajectoryNode>(memory_.nodes(), compose(correction, leaf.pose), leaf.update,
                                                leaf.scan, past);
  }
  std::vector<GridMap> maps(particles_.size(), map);  // copies share every tile
  for (size_t i = 0; i < particles_.size(); ++i) {
    Particle& p = particles_[i];
    p.pose = compose(correction, p.pose);
    p.node = std::move(nodes[i]);
    p.map = std::move(maps[i]);
  }
  ++stats_.rebases;
  stats_.phases.rebase_s += watch.seconds();
  failed_ = false;
}

double ParticleFilter::weight_gain() const {
  const size_t count = config_.ogain_particles > 0 ? static_cast<size_t>(config_.ogain_particles)
                                                   : std::max<size_t>(1, particles_.size());
  return 1.0 / (config_.ogain * static_cast<double>(count));
}

std::vector<double> ParticleFilter::weights() const {
  std::vector<double> log_weights(particles_.size());
  for (size_t i = 0; i < particles_.size(); ++i) log_weights[i] = particles_[i].log_weight;
  return normalize_log_weights(log_weights, weight_gain());
}

size_t ParticleFilter::best_index() const {
  size_t best = 0;
  for (size_t i = 1; i < particles_.size(); ++i)
    if (particles_[i].lineage_log_likelihood > particles_[best].lineage_log_likelihood) best = i;
  return best;
}

std::vector<const TrajectoryNode*> ParticleFilter::best_path() const {
  if (particles_.empty()) return {};
  return lineage(particles_[best_index()].node.get());
}

std::vector<TimedPose> ParticleFilter::best_trajectory() const {
  if (particles_.empty()) return {};
  return trajectory_of(best_index());
}

std::vector<TimedPose> ParticleFilter::trajectory_of(size_t particle) const {
  return interpolate_path(lineage(particles_.at(particle).node.get()), scans_);
}

MapImage ParticleFilter::best_map() const {
  return render_map(best_path(), config_, config_);
}

void ParticleFilter::account_memory() {
  const bool trace = update_ % kMemoryTraceEvery == 0;
  if (!budget_.enabled() && !trace) return;  // O(N): only when needed
  const FilterMemory mem = memory();
  const size_t held = mem.total_bytes();
  const int n = static_cast<int>(particles_.size());
  if (trace) {
    // The explored area: the tiles the best particle's map holds.
    const double tile_m = GridMap::kTileSize * config_.delta_m;
    const double area_m2 = n ? static_cast<double>(particles_[best_index()].map.tile_count()) * tile_m * tile_m : 0.0;
    stats_.memory_trace.push_back(
        {update_, n, held, mem.tile_bytes + mem.tile_index_bytes, mem.trajectory_bytes, area_m2});
  }
  if (!budget_.enabled()) return;
  const size_t reserve = map_reserve_bytes();
  target_particles_ = budget_.plan(held, reserve, n);
  if (n == 1 && held > budget_.usable_bytes(reserve)) stats_.over_budget_with_one_particle = true;
}

size_t ParticleFilter::map_reserve_bytes() const {
  if (particles_.empty()) return 0;
  return memory_.map_reserve_bytes(particles_[best_index()].map);
}

FilterMemory ParticleFilter::memory() const {
  FilterMemory m = memory_.measure(particles_, scans_.capacity() * sizeof(ScanRecord));
  m.back_end_bytes = back_end_bytes_;
  return m;
}

}  // namespace rbpf
