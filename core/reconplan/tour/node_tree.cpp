#include "reconplan/tour/node_tree.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <utility>

namespace reconplan::tsp {
namespace {

constexpr std::uint32_t kLeafSize = 8;
// Box bounds are shrunk by this factor before pruning: the gap's squared norm is summed by hand,
// a node's by Eigen, possibly in another order; the margin covers those few ulps, so a pruned
// box never held a better node.
constexpr double kBoundMargin = 1.0 - 1e-12;

struct Candidate {
  double key;
  std::uint32_t node;
  bool operator<(const Candidate& other) const {
    return key < other.key || (key == other.key && node < other.node);
  }
};

}  // namespace

NodeTree::NodeTree(const std::vector<Vec3d>& nodes)
    : nodes_(nodes), order_(nodes.size()), leaf_of_(nodes.size(), -1), removed_(nodes.size(), 0) {
  std::iota(order_.begin(), order_.end(), 0u);
  if (!nodes.empty()) {
    tree_.reserve(2 * (nodes.size() / kLeafSize + 1));
    build(0, static_cast<std::uint32_t>(nodes.size()), -1);
  }
}

std::int32_t NodeTree::build(std::uint32_t begin, std::uint32_t end, std::int32_t parent) {
  const auto id = static_cast<std::int32_t>(tree_.size());
  tree_.emplace_back();
  Box box{nodes_[order_[begin]], nodes_[order_[begin]]};
  for (std::uint32_t k = begin; k < end; ++k) {
    box.lo = box.lo.cwiseMin(nodes_[order_[k]]);
    box.hi = box.hi.cwiseMax(nodes_[order_[k]]);
  }
  tree_[id].box = box;
  tree_[id].begin = begin;
  tree_[id].end = end;
  tree_[id].parent = parent;
  tree_[id].present = end - begin;
  if (end - begin <= kLeafSize) {
    for (std::uint32_t k = begin; k < end; ++k) leaf_of_[order_[k]] = id;
    return id;
  }
  // Split at the median of the widest axis.
  int axis = 0;
  (box.hi - box.lo).maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) { return nodes_[a][axis] < nodes_[b][axis]; });
  const std::int32_t left = build(begin, mid, id);
  const std::int32_t right = build(mid, end, id);
  tree_[id].left = left;
  tree_[id].right = right;
  return id;
}

double NodeTree::box_distance_sq(std::uint32_t i, const Box& box) const {
  double sum = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double q = nodes_[i][a];
    const double gap = q < box.lo[a] ? box.lo[a] - q : (q > box.hi[a] ? q - box.hi[a] : 0.0);
    sum += gap * gap;
  }
  return sum * kBoundMargin;
}

void NodeTree::push_children(std::uint32_t i, const TreeNode& t, std::vector<Pending>& stack) const {
  // The nearer child is searched first (pushed last), so the answer tightens early; each child
  // carries its bound, computed once.
  const Pending left{t.left, box_distance_sq(i, tree_[t.left].box)};
  const Pending right{t.right, box_distance_sq(i, tree_[t.right].box)};
  stack.push_back(left.bound_sq <= right.bound_sq ? right : left);
  stack.push_back(left.bound_sq <= right.bound_sq ? left : right);
}

std::vector<std::uint32_t> NodeTree::nearest(std::uint32_t i, std::size_t k) const {
  k = std::min(k, nodes_.empty() ? std::size_t(0) : nodes_.size() - 1);
  std::priority_queue<Candidate> best;  // the k best so far, worst on top
  if (k == 0) return {};
  std::vector<Pending> stack = {{0, 0.0}};
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    const TreeNode& t = tree_[p.node];
    if (best.size() == k && p.bound_sq > best.top().key) continue;
    if (t.left < 0) {
      for (std::uint32_t m = t.begin; m < t.end; ++m) {
        const std::uint32_t j = order_[m];
        if (j == i) continue;
        const Candidate c{(nodes_[i] - nodes_[j]).squaredNorm(), j};
        if (best.size() < k) {
          best.push(c);
        } else if (c < best.top()) {
          best.pop();
          best.push(c);
        }
      }
      continue;
    }
    push_children(i, t, stack);
  }
  std::vector<std::uint32_t> out(best.size());
  for (std::size_t m = out.size(); m-- > 0;) {
    out[m] = best.top().node;
    best.pop();
  }
  return out;
}

std::optional<std::uint32_t> NodeTree::nearest_present(std::uint32_t i) const {
  if (tree_.empty()) return std::nullopt;
  std::optional<Candidate> best;
  std::vector<Pending> stack = {{0, 0.0}};
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    const TreeNode& t = tree_[p.node];
    if (t.present == 0) continue;
    // Ranked by the distance itself (not its square), as the start tour's leg cost: two nodes
    // whose squares differ can have the same rounded distance, and then the smaller index wins.
    if (best && std::sqrt(p.bound_sq) > best->key) continue;
    if (t.left < 0) {
      for (std::uint32_t m = t.begin; m < t.end; ++m) {
        const std::uint32_t j = order_[m];
        if (j == i || removed_[j]) continue;
        const Candidate c{std::sqrt((nodes_[i] - nodes_[j]).squaredNorm()), j};
        if (!best || c < *best) best = c;
      }
      continue;
    }
    push_children(i, t, stack);
  }
  if (!best) return std::nullopt;
  return best->node;
}

void NodeTree::remove(std::uint32_t j) {
  if (removed_[j]) return;
  removed_[j] = 1;
  for (std::int32_t t = leaf_of_[j]; t >= 0; t = tree_[t].parent) --tree_[t].present;
}

}  // namespace reconplan::tsp
