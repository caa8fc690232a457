// Runs a CARMEN log through the filter the way `rbpf-slam map` does and scores
// the trajectory against a relations file: the shared body of the e2e tests.
#pragma once

#include <string>

#include "core/particle_filter.h"
#include "io/carmen_reader.h"
#include "io/evaluator.h"

namespace rbpf::test {

struct PipelineResult {
  EvaluationResult eval;
  FilterStats stats;
  MapImage map;
};

inline PipelineResult map_and_evaluate(const std::string& log, const std::string& relations,
                                       const SlamConfig& config) {
  CarmenReader reader(log);
  ParticleFilter filter(config);
  LaserScan scan;
  while (reader.next_scan(scan)) filter.process(scan);
  PipelineResult r;
  r.eval = evaluate_relations(filter.best_trajectory(), read_relations(relations));
  r.stats = filter.stats();
  r.map = filter.best_map();
  return r;
}

}  // namespace rbpf::test
