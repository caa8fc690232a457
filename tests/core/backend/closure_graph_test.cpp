// ClosureGraph on a hand-built path: 11 poses 1 m apart along x, no scans
// (the graph needs none). A closure node 0 -> node 10 measuring (10, 0, 0)
// agrees with the path, so the optimum is the path itself; one node 0 ->
// node 5 measuring (5, 1, 0) puts node 5 a metre off the chain that the
// other closure holds straight: it is the one pruned.
#include "core/backend/closure_graph.h"
#include "core/slam_config.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace rbpf {
namespace {

class StraightPath {
 public:
  StraightPath() {
    for (int u = 0; u <= 10; ++u) {
      auto parent = nodes_.empty() ? nullptr : nodes_.back();
      nodes_.push_back(std::make_shared<const TrajectoryNode>(Pose2{1.0 * u, 0.0, 0.0}, u, nullptr, parent));
    }
  }
  std::vector<const TrajectoryNode*> path() const { return lineage(nodes_.back().get()); }

 private:
  std::vector<std::shared_ptr<const TrajectoryNode>> nodes_;
};

void expect_the_path(const std::vector<Pose2>& poses) {
  ASSERT_EQ(11u, poses.size());
  for (size_t u = 0; u < poses.size(); ++u) {
    EXPECT_NEAR(1.0 * static_cast<double>(u), poses[u].x, 1e-6) << u;
    EXPECT_NEAR(0.0, poses[u].y, 1e-6) << u;
    EXPECT_NEAR(0.0, poses[u].theta, 1e-6) << u;
  }
}

TEST(ClosureGraph, AClosureEdgeHoldsTheLoopSigmasAndIsRobust) {
  SlamConfig c;
  c.loop_sigma_m = 0.5;
  c.loop_sigma_rad = 0.1;
  const PoseGraphEdge e = ClosureGraph(c).closure_edge(3, 7, {1, 2, 0.5});
  EXPECT_EQ(3, e.from);
  EXPECT_EQ(7, e.to);
  EXPECT_EQ(1.0, e.measurement.x);
  EXPECT_EQ(2.0, e.measurement.y);
  EXPECT_EQ(0.5, e.measurement.theta);
  EXPECT_DOUBLE_EQ(4.0, e.information(0, 0));  // 1 / 0.5²
  EXPECT_DOUBLE_EQ(4.0, e.information(1, 1));
  EXPECT_DOUBLE_EQ(100.0, e.information(2, 2));  // 1 / 0.1²
  EXPECT_EQ(0.0, e.information(0, 1));
  EXPECT_TRUE(e.robust);
}

TEST(ClosureGraph, AClosureThatAgreesLeavesThePathAsItIs) {
  const StraightPath path;
  ClosureGraph graph{SlamConfig{}};
  EXPECT_TRUE(graph.empty());
  graph.add(graph.closure_edge(0, 10, {10, 0, 0}));
  const ClosureGraph::Result r = graph.optimise(path.path());
  ASSERT_TRUE(r.poses);
  expect_the_path(*r.poses);
  EXPECT_EQ(1u, r.optimisations);
  EXPECT_EQ(0u, r.dropped_older);
  EXPECT_EQ(1u, graph.closures().size());
}

TEST(ClosureGraph, AnOlderClosureTheOthersContradictIsDropped) {
  const StraightPath path;
  ClosureGraph graph{SlamConfig{}};
  graph.add(graph.closure_edge(0, 5, {5, 1, 0}));
  graph.add(graph.closure_edge(0, 10, {10, 0, 0}));
  const ClosureGraph::Result r = graph.optimise(path.path());
  ASSERT_TRUE(r.poses);
  expect_the_path(*r.poses);  // optimised again without it
  EXPECT_EQ(2u, r.optimisations);
  EXPECT_EQ(1u, r.dropped_older);
  ASSERT_EQ(1u, graph.closures().size());
  EXPECT_EQ(10, graph.closures()[0].to);
}

TEST(ClosureGraph, ANewestClosureTheOthersContradictEndsWithNoPoses) {
  const StraightPath path;
  ClosureGraph graph{SlamConfig{}};
  graph.add(graph.closure_edge(0, 10, {10, 0, 0}));
  graph.add(graph.closure_edge(0, 5, {5, 1, 0}));
  const ClosureGraph::Result r = graph.optimise(path.path());
  EXPECT_FALSE(r.poses);
  EXPECT_EQ(1u, r.optimisations);
  EXPECT_EQ(0u, r.dropped_older);
  ASSERT_EQ(1u, graph.closures().size());  // dropped for good
  EXPECT_EQ(10, graph.closures()[0].to);
  // The next optimisation has only the closure that agrees.
  const ClosureGraph::Result again = graph.optimise(path.path());
  ASSERT_TRUE(again.poses);
  expect_the_path(*again.poses);
}

TEST(ClosureGraph, ALooserBoundKeepsBoth) {
  // The same two closures, the bound far beyond any error they can have
  // (a metre over loop_sigma_m = 0.05 m is 20 sigma): both stay, and node 5
  // is pulled off the line.
  SlamConfig c;
  c.loop_max_residual = 1000.0;
  const StraightPath path;
  ClosureGraph graph(c);
  graph.add(graph.closure_edge(0, 10, {10, 0, 0}));
  graph.add(graph.closure_edge(0, 5, {5, 1, 0}));
  const ClosureGraph::Result r = graph.optimise(path.path());
  ASSERT_TRUE(r.poses);
  EXPECT_EQ(2u, graph.closures().size());
  EXPECT_GT((*r.poses)[5].y, 0.05);
}

}  // namespace
}  // namespace rbpf
