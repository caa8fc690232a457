// Runs a CARMEN log through the pipeline (filter + loop closure) the way `rbpf-slam map` does and scores
// the trajectory against a relations file: the shared body of the e2e tests.
#pragma once

#include <string>

#include "core/slam_pipeline.h"
#include "io/log/carmen_reader.h"
#include "io/eval/evaluator.h"

namespace rbpf::test {

struct PipelineResult {
  EvaluationResult eval;
  FilterStats stats;
  LoopStats loops;
  MapImage map;
  std::vector<TimedPose> trajectory;
};

inline PipelineResult map_and_evaluate(const std::string& log, const std::string& relations,
                                       const SlamConfig& config) {
  CarmenReader reader(log);
  SlamPipeline pipeline(config);
  LaserScan scan;
  while (reader.next_scan(scan)) pipeline.process(scan);
  pipeline.finish();
  const ParticleFilter& filter = pipeline.filter();
  PipelineResult r;
  r.trajectory = filter.best_trajectory();
  r.eval = evaluate_relations(r.trajectory, read_relations(relations));
  r.stats = filter.stats();
  r.loops = pipeline.loop_closer().stats();
  r.map = filter.best_map();
  return r;
}

}  // namespace rbpf::test
