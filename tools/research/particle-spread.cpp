// particle-spread LOG --relations F [--at S]... [--every S] [filter options]:
// how different the particles are while a log is mapped, and how far each
// one is from the ground truth.
//
// At each checkpoint (seconds since the first scan) every particle's path so
// far is scored with the Kümmerle et al. (2009) metric on the relations whose
// two times both lie before the checkpoint, and one row is printed:
//   t_s relations best_m min_m median_m max_m ancestor_update updates resamplings
// best_m is the particle `rbpf-slam map` would output; min_m..max_m is the
// spread over the set; ancestor_update is the update of the particles' most
// recent common ancestor: everything before it is one path for all of them.
// A loop can only be closed by a particle whose path is right, so when
// min_m is already large before the robot comes back, no weighting can pick a
// good one: the set has lost its diversity. The last row is the end of the
// log. Takes the same filter options as `rbpf-slam map` (--quiet: no header).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/options/slam_options.h"
#include "core/filter/particle_filter.h"
#include "core/trajectory/trajectory_tree.h"
#include "io/log/carmen_reader.h"
#include "io/eval/evaluator.h"
#include "io/eval/relations.h"

namespace {

using namespace rbpf;

void print_row(const ParticleFilter& f, const std::vector<Relation>& relations, double t0_s, double t_s) {
  std::vector<Relation> seen;
  for (const Relation& r : relations)
    if (r.t1_s <= t_s && r.t2_s <= t_s) seen.push_back(r);
  const std::vector<Particle>& ps = f.particles();
  std::vector<double> err(ps.size(), 0.0);
  if (!seen.empty())
    for (size_t i = 0; i < ps.size(); ++i) err[i] = evaluate_relations(f.trajectory_of(i), seen).trans_m.mean;
  std::vector<const TrajectoryNode*> leaves;
  for (const Particle& p : ps) leaves.push_back(p.node.get());
  const TrajectoryNode* ancestor = common_ancestor(leaves);
  const double best = err.empty() ? 0.0 : err[f.best_index()];
  std::vector<double> sorted = err;
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](size_t i) { return sorted.empty() ? 0.0 : sorted[i]; };
  std::printf("%9.1f %9zu %8.4f %8.4f %8.4f %8.4f %15d %7zu %11zu\n", t_s - t0_s, seen.size(), best, at(0),
              at(sorted.size() / 2), at(sorted.empty() ? 0 : sorted.size() - 1), ancestor ? ancestor->update : -1,
              f.stats().updates, f.stats().resamplings);
  std::fflush(stdout);
}

int run(const std::string& log, const std::string& relations_path, std::vector<double> at_s, double every_s,
        const SlamOptions& options) {
  const SlamConfig config = build_config(options);
  const std::vector<Relation> relations = read_relations(relations_path);
  std::sort(at_s.begin(), at_s.end());
  ParticleFilter filter(config);
  CarmenReaderOptions ro;
  ro.on_warning = [](const std::string& w) { std::fprintf(stderr, "warning: %s (line skipped)\n", w.c_str()); };
  CarmenReader reader(log, ro);
  if (!options.quiet) {
    std::printf("# %s: %d particles, seed %llu\n", log.c_str(), config.particles,
                static_cast<unsigned long long>(config.seed));
    std::printf("#     t_s relations   best_m    min_m median_m    max_m ancestor_update updates resamplings\n");
  }
  LaserScan scan;
  double t0_s = 0.0, last_s = 0.0, next_every_s = every_s;
  bool first = true;
  size_t next = 0;
  while (reader.next_scan(scan)) {
    if (first) t0_s = scan.timestamp_s;
    first = false;
    const double t = scan.timestamp_s - t0_s;
    // Rows for the checkpoints this scan has passed, before it is processed.
    for (; next < at_s.size() && t > at_s[next]; ++next) print_row(filter, relations, t0_s, last_s);
    if (every_s > 0.0 && t > next_every_s) {
      print_row(filter, relations, t0_s, last_s);
      while (next_every_s < t) next_every_s += every_s;
    }
    filter.process(scan);
    last_s = scan.timestamp_s;
  }
  if (first) {
    std::fprintf(stderr, "particle-spread: %s holds no laser scan\n", log.c_str());
    return 1;
  }
  if (!reader.stats().stream_error.empty())
    std::fprintf(stderr, "warning: %s; used the scans read before it\n", reader.stats().stream_error.c_str());
  print_row(filter, relations, t0_s, last_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"particle-spread: the particles' diversity and accuracy over a CARMEN log"};
  std::string log, relations;
  std::vector<double> at_s;
  double every_s = 0.0;
  SlamOptions options;
  app.add_option("log", log, "CARMEN log")->required();
  app.add_option("--relations", relations, "ground-truth relations (Kümmerle et al. 2009)")->required();
  app.add_option("--at", at_s, "checkpoint, seconds after the first scan (repeatable)");
  app.add_option("--every", every_s, "a checkpoint every S seconds")->check(CLI::NonNegativeNumber);
  rbpf::add_slam_options(&app, options);
  CLI11_PARSE(app, argc, argv);
  try {
    return run(log, relations, at_s, every_s, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "particle-spread: %s\n", e.what());
    return 1;
  }
}
