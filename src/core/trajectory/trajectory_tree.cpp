#include "core/trajectory/trajectory_tree.h"

#include <algorithm>

namespace rbpf {

TrajectoryNode::~TrajectoryNode() {
  // Unlink ancestors we are the last owner of one by one, instead of letting
  // each destructor recurse into its parent's.
  std::shared_ptr<const TrajectoryNode> p = std::move(parent);
  while (p && p.use_count() == 1) {
    std::shared_ptr<const TrajectoryNode> next =
        std::move(const_cast<TrajectoryNode&>(*p).parent);
    p = std::move(next);
  }
}

std::vector<const TrajectoryNode*> lineage(const TrajectoryNode* leaf) {
  std::vector<const TrajectoryNode*> path;
  for (const TrajectoryNode* n = leaf; n; n = n->parent.get()) path.push_back(n);
  std::reverse(path.begin(), path.end());
  return path;
}

const TrajectoryNode* common_ancestor(const std::vector<const TrajectoryNode*>& leaves) {
  if (leaves.empty()) return nullptr;
  std::vector<const TrajectoryNode*> front = leaves;
  for (;;) {
    int latest = -1;
    bool all_same = true;
    for (const TrajectoryNode* n : front) {
      if (!n) return nullptr;
      latest = std::max(latest, n->update);
      all_same = all_same && n == front.front();
    }
    if (all_same) return front.front();
    for (const TrajectoryNode*& n : front)
      if (n->update == latest) n = n->parent.get();
  }
}

}  // namespace rbpf
