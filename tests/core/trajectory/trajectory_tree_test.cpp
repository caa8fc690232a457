// TrajectoryTree: lineage order, shared ancestry and its lifetime, and the
// iterative release of very long chains (no recursion, so no stack overflow).
#include "core/trajectory/trajectory_tree.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace rbpf {
namespace {

using NodePtr = std::shared_ptr<const TrajectoryNode>;

NodePtr node(double x, int update, NodePtr parent, std::shared_ptr<const LaserScan> scan = nullptr) {
  return std::make_shared<const TrajectoryNode>(Pose2{x, 0.0, 0.0}, update, std::move(scan),
                                                std::move(parent));
}

TEST(TrajectoryTreeTest, LineageIsRootFirst) {
  auto scan = std::make_shared<const LaserScan>();
  const NodePtr root = node(0.0, 0, nullptr, scan);
  const NodePtr mid = node(1.0, 1, root);
  const NodePtr leaf = node(2.0, 2, mid);
  const std::vector<const TrajectoryNode*> path = lineage(leaf.get());
  ASSERT_EQ(3u, path.size());
  EXPECT_EQ(root.get(), path[0]);
  EXPECT_EQ(mid.get(), path[1]);
  EXPECT_EQ(leaf.get(), path[2]);
  for (int u = 0; u < 3; ++u) {
    EXPECT_EQ(u, path[static_cast<size_t>(u)]->update);
    EXPECT_EQ(static_cast<double>(u), path[static_cast<size_t>(u)]->pose.x);
  }
  EXPECT_EQ(scan.get(), path[0]->scan.get());
  EXPECT_EQ(nullptr, path[1]->scan.get());
  // A root is its own lineage; no node has none.
  EXPECT_EQ((std::vector<const TrajectoryNode*>{root.get()}), lineage(root.get()));
  EXPECT_TRUE(lineage(nullptr).empty());
}

TEST(TrajectoryTreeTest, SiblingsShareTheirAncestry) {
  // root -> a -> {b, c}: b and c are two particles resampled from a.
  const NodePtr root = node(0.0, 0, nullptr);
  const NodePtr a = node(1.0, 1, root);
  NodePtr b = node(2.0, 2, a);
  NodePtr c = node(2.5, 2, a);
  const auto pb = lineage(b.get()), pc = lineage(c.get());
  ASSERT_EQ(3u, pb.size());
  ASSERT_EQ(3u, pc.size());
  EXPECT_EQ(pb[0], pc[0]);  // the same node objects, not copies
  EXPECT_EQ(pb[1], pc[1]);
  EXPECT_NE(pb[2], pc[2]);
  EXPECT_EQ(3, a.use_count());  // our handle and two children

  // Dropping one sibling keeps the shared past alive for the other.
  std::weak_ptr<const TrajectoryNode> weak_b = b;
  b.reset();
  EXPECT_TRUE(weak_b.expired());
  EXPECT_EQ(2, a.use_count());
  EXPECT_EQ(3u, lineage(c.get()).size());
  EXPECT_EQ(a.get(), lineage(c.get())[1]);
}

TEST(TrajectoryTreeTest, CommonAncestorOfATree) {
  // root(0) - a(1) - b(2) - c(3)        (c's parent is b, and so on)
  //              a(1) - d(2) - e(3) - f(4)
  //  other(0)  (another tree)
  const NodePtr root = node(0.0, 0, nullptr);
  const NodePtr a = node(1.0, 1, root);
  const NodePtr b = node(2.0, 2, a);
  const NodePtr c = node(3.0, 3, b);
  const NodePtr d = node(2.5, 2, a);
  const NodePtr e = node(3.5, 3, d);
  const NodePtr f = node(4.5, 4, e);
  const NodePtr other = node(9.0, 0, nullptr);
  EXPECT_EQ(a.get(), common_ancestor({c.get(), e.get()}));
  EXPECT_EQ(a.get(), common_ancestor({c.get(), f.get()}));  // leaves at different depths
  EXPECT_EQ(a.get(), common_ancestor({b.get(), f.get(), e.get()}));
  EXPECT_EQ(e.get(), common_ancestor({e.get(), f.get()}));   // e is on f's path: e itself
  EXPECT_EQ(c.get(), common_ancestor({c.get(), c.get()}));
  EXPECT_EQ(f.get(), common_ancestor({f.get()}));
  EXPECT_EQ(nullptr, common_ancestor({}));
  EXPECT_EQ(nullptr, common_ancestor({c.get(), nullptr}));
  EXPECT_EQ(nullptr, common_ancestor({c.get(), other.get()}));
}

TEST(TrajectoryTreeTest, ADeadLineageIsReleased) {
  std::weak_ptr<const TrajectoryNode> weak_root, weak_mid;
  NodePtr leaf;
  {
    const NodePtr root = node(0.0, 0, nullptr);
    const NodePtr mid = node(1.0, 1, root);
    weak_root = root;
    weak_mid = mid;
    leaf = node(2.0, 2, mid);
  }
  EXPECT_FALSE(weak_root.expired());  // held through the leaf
  EXPECT_FALSE(weak_mid.expired());
  leaf.reset();
  EXPECT_TRUE(weak_mid.expired());
  EXPECT_TRUE(weak_root.expired());
}

TEST(TrajectoryTreeTest, MillionNodeChainIsReleasedWithoutRecursion) {
  // A recursive release would need ~10^6 nested destructor frames, far beyond
  // an 8 MiB stack; the iterative one needs a constant few.
  constexpr int kNodes = 1000000;
  NodePtr leaf = node(0.0, 0, nullptr);
  std::weak_ptr<const TrajectoryNode> weak_root = leaf;
  for (int i = 1; i < kNodes; ++i) leaf = node(i, i, std::move(leaf));
  EXPECT_EQ(static_cast<size_t>(kNodes), lineage(leaf.get()).size());
  leaf.reset();
  EXPECT_TRUE(weak_root.expired());
}

TEST(TrajectoryTreeTest, ReleaseStopsAtASharedAncestor) {
  // Two million-node branches from one common node: releasing one branch must
  // stop at the shared node and leave the other branch whole.
  constexpr int kNodes = 1000000;
  const NodePtr root = node(0.0, 0, nullptr);
  NodePtr fork = node(1.0, 1, root);
  NodePtr left = fork, right = fork;
  for (int i = 2; i < kNodes; ++i) {
    left = node(i, i, std::move(left));
    right = node(-i, i, std::move(right));
  }
  std::weak_ptr<const TrajectoryNode> weak_fork = fork;
  fork.reset();
  left.reset();
  ASSERT_FALSE(weak_fork.expired());
  const auto path = lineage(right.get());
  ASSERT_EQ(static_cast<size_t>(kNodes), path.size());
  EXPECT_EQ(root.get(), path[0]);
  EXPECT_EQ(weak_fork.lock().get(), path[1]);
  EXPECT_EQ(-(kNodes - 1.0), path.back()->pose.x);
  right.reset();
  EXPECT_TRUE(weak_fork.expired());
  EXPECT_EQ(1, root.use_count());
}

}  // namespace
}  // namespace rbpf
