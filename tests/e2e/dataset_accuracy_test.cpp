// Accuracy on the benchmark logs at N = 30, seed 0: the defaults (loop closure
// on) against the loop-closure issue's bounds, and --preset gmapping against
// GMapping's own figures (parity). Skipped when the logs are absent. The
// spread over seeds is tools/results.py's (docs/RESULTS.md), not CI's.
#include <gtest/gtest.h>

#include <cstdio>

#include "../io/io_test_util.h"
#include "mapping_pipeline.h"

namespace rbpf {
namespace {

struct DatasetCase {
  const char* name;
  const char* preset;  // "" : the defaults
  double max_trans_m;  // bound on the mean translational error
};

class DatasetAccuracy : public ::testing::TestWithParam<DatasetCase> {};

TEST_P(DatasetAccuracy, MeanTranslationalErrorWithinBound) {
  const DatasetCase c = GetParam();
  const std::string log = test::dataset_path(std::string(c.name) + ".clf.gz");
  const std::string relations = test::dataset_path(std::string(c.name) + ".relations");
  if (log.empty() || relations.empty())
    GTEST_SKIP() << c.name << " not found in $RBPF_DATASETS or ../shared/datasets";

  SlamConfig config;  // N = 30, seed 0, all cores
  if (*c.preset) apply_preset(c.preset, config);
  const test::PipelineResult r = test::map_and_evaluate(log, relations, config);
  std::printf("%s%s%s: %.4f +- %.4f m, %.3f +- %.3f deg over %zu relations, %zu updates, %zu closures\n", c.name,
              *c.preset ? " --preset " : "", c.preset,
              r.eval.trans_m.mean, r.eval.trans_m.stddev, r.eval.rot_deg.mean,
              r.eval.rot_deg.stddev, r.eval.matched, r.stats.updates, r.loops.accepted);
  EXPECT_EQ(r.eval.matched, r.eval.relations);
  EXPECT_LE(r.eval.trans_m.mean, c.max_trans_m);
}

INSTANTIATE_TEST_SUITE_P(Benchmarks, DatasetAccuracy,
                         // Defaults: seed 0 of the bounds on the mean over seeds
                         // (MIT <= 0.10 m; Intel, ACES: the GMapping-parity bounds).
                         // --preset gmapping: the RBPF core's acceptance bounds and, on
                         // MIT, upstream GMapping's 1.32 m (its loops stay open).
                         ::testing::Values(DatasetCase{"intel", "", 0.040}, DatasetCase{"aces", "", 0.050},
                                           DatasetCase{"mit-killian", "", 0.10},
                                           DatasetCase{"intel", "gmapping", 0.040},
                                           DatasetCase{"aces", "gmapping", 0.050},
                                           DatasetCase{"mit-killian", "gmapping", 1.32}),
                         [](const auto& info) {
                           std::string n = std::string(info.param.name) +
                                           (*info.param.preset ? std::string("_") + info.param.preset : "");
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace rbpf
