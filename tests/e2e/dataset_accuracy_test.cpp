// Accuracy on the benchmark logs with GMapping's default parameters and N = 30
// (the acceptance bounds of the RBPF core). Skipped when the logs are absent.
#include <gtest/gtest.h>

#include <cstdio>

#include "../io/io_test_util.h"
#include "mapping_pipeline.h"

namespace rbpf {
namespace {

struct DatasetCase {
  const char* name;
  double max_trans_m;  // bound on the mean translational error
};

class DatasetAccuracy : public ::testing::TestWithParam<DatasetCase> {};

TEST_P(DatasetAccuracy, MeanTranslationalErrorWithinBound) {
  const DatasetCase c = GetParam();
  const std::string log = test::dataset_path(std::string(c.name) + ".clf.gz");
  const std::string relations = test::dataset_path(std::string(c.name) + ".relations");
  if (log.empty() || relations.empty())
    GTEST_SKIP() << c.name << " not found in $RBPF_DATASETS or ../shared/datasets";

  SlamConfig config;  // defaults: N = 30, seed 0, all cores
  const test::PipelineResult r = test::map_and_evaluate(log, relations, config);
  std::printf("%s: %.4f +- %.4f m, %.3f +- %.3f deg over %zu relations, %zu updates\n", c.name,
              r.eval.trans_m.mean, r.eval.trans_m.stddev, r.eval.rot_deg.mean,
              r.eval.rot_deg.stddev, r.eval.matched, r.stats.updates);
  EXPECT_EQ(r.eval.matched, r.eval.relations);
  EXPECT_LE(r.eval.trans_m.mean, c.max_trans_m);
}

INSTANTIATE_TEST_SUITE_P(Benchmarks, DatasetAccuracy,
                         // Intel and ACES: the RBPF core's acceptance bounds. MIT
                         // Killian: upstream GMapping's 1.32 m, a regression bound; the
                         // core's target of 0.50 m is not met yet (0.87 m at N = 30,
                         // docs/RESULTS.md): the long loops do not close.
                         ::testing::Values(DatasetCase{"intel", 0.040}, DatasetCase{"aces", 0.050},
                                           DatasetCase{"mit-killian", 1.32}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace rbpf
