// Accuracy on the benchmark logs at N = 30, seed 0: the defaults (loop closure
// on) against the bounds the back-end is held to, and --preset gmapping against
// GMapping's own figures (parity). Skipped when the logs are absent. The
// spread over seeds is tools/docs/results.py's (docs/RESULTS.md), not CI's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "../io/io_test_util.h"
#include "core/slam_config.h"
#include "mapping_pipeline.h"

namespace rbpf {
namespace {

struct DatasetCase {
  const char* name;
  const char* preset;  // "" : the defaults
  double max_trans_m;  // bound on the mean translational error
  double max_free_outside = 1.0;  // bound on free_outside_share()
};

// The share of the map's free cells outside the walls: outside the bounding
// box of the occupied cells between their 1st and 99th percentiles in x and y
// (a few hits far out, through windows, do not stretch it). No-return beams
// that clear free space to the horizon put about a third of Intel's there.
double free_outside_share(const MapImage& m) {
  std::vector<int> cols, rows;
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c)
      if (m.at(c, r) == 100) cols.push_back(c), rows.push_back(r);
  if (cols.empty()) return 0.0;
  auto quantile = [](std::vector<int> v, double q) {
    const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  };
  const int c0 = quantile(cols, 0.01), c1 = quantile(cols, 0.99);
  const int r0 = quantile(rows, 0.01), r1 = quantile(rows, 0.99);
  size_t free = 0, outside = 0;
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c)
      if (m.at(c, r) == 0) {
        ++free;
        outside += c < c0 || c > c1 || r < r0 || r > r1;
      }
  return free ? static_cast<double>(outside) / static_cast<double>(free) : 0.0;
}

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
  const double outside = free_outside_share(r.map);
  std::printf("%s%s%s: %.4f +- %.4f m, %.3f +- %.3f deg over %zu relations, %zu updates, %zu closures; "
              "%.1f%% of the free cells outside the walls\n", c.name,
              *c.preset ? " --preset " : "", c.preset,
              r.eval.trans_m.mean, r.eval.trans_m.stddev, r.eval.rot_deg.mean,
              r.eval.rot_deg.stddev, r.eval.matched, r.stats.updates, r.loops.accepted, 100.0 * outside);
  EXPECT_EQ(r.eval.matched, r.eval.relations);
  EXPECT_LE(r.eval.trans_m.mean, c.max_trans_m);
  EXPECT_LE(outside, c.max_free_outside);
}

INSTANTIATE_TEST_SUITE_P(Benchmarks, DatasetAccuracy,
                         // Defaults: seed 0 of the bounds on the mean over seeds
                         // (MIT <= 0.10 m; Intel, ACES: the GMapping-parity bounds).
                         // --preset gmapping: the RBPF core's acceptance bounds and, on
                         // MIT, upstream GMapping's 1.32 m (its loops stay open).
                         // Intel's free space outside the walls: <= 3% with no-returns
                         // clearing 5 m (docs/MAPS.md: far more when they cleared 50 m).
                         ::testing::Values(DatasetCase{"intel", "", 0.040, 0.03}, DatasetCase{"aces", "", 0.050},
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
