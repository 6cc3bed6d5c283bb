#pragma once
// Nearest-node queries over a tour's nodes (home and the views) with a k-d tree, for the two
// searches that compare every node with every other: the neighbour lists of the local search and
// the greedy nearest-neighbour start tours. At a district's 99,202 views both were O(n²) (a start
// tour per restart: 8 × 4.9·10⁹ distances); the tree answers each query in about O(log n).
//
// The answers are those of the exhaustive comparison, bit for bit, ties included: a query ranks
// candidates by (distance, index) with distances computed as (a − b).squaredNorm() (and its square
// root), and prunes a subtree only when the same expression on the gap to its box, which can only
// be smaller, is strictly larger than the current answer. So plans do not change.
#include <cstdint>
#include <optional>
#include <vector>

#include "reconplan/geometry/types.h"

namespace reconplan::tsp {

class NodeTree {
 public:
  /// The tree over `nodes` (kept by reference: it must outlive the tree); all nodes start present.
  explicit NodeTree(const std::vector<Vec3d>& nodes);

  /// The `k` nodes nearest to node `i` (i itself excluded, removed nodes included), nearest
  /// first, ties by the smaller index: the first k of all (squared distance, index) pairs sorted.
  std::vector<std::uint32_t> nearest(std::uint32_t i, std::size_t k) const;

  /// The present node nearest to node `i` (i excluded), ties by the smaller index; none if no
  /// other node is present.
  std::optional<std::uint32_t> nearest_present(std::uint32_t i) const;

  /// Takes node `j` out of nearest_present's answers (a start tour's visited nodes).
  void remove(std::uint32_t j);

 private:
  struct Box {
    Vec3d lo, hi;
  };
  struct TreeNode {
    Box box;
    std::uint32_t begin = 0, end = 0;  ///< its nodes: order_[begin, end)
    std::int32_t left = -1, right = -1;  ///< children (-1: a leaf)
    std::int32_t parent = -1;
    std::uint32_t present = 0;  ///< nodes below it not removed
  };
  /// A subtree still to search and the lower bound of its squared distances (0 for the root).
  struct Pending {
    std::int32_t node;
    double bound_sq;
  };
  std::int32_t build(std::uint32_t begin, std::uint32_t end, std::int32_t parent);
  void push_children(std::uint32_t i, const TreeNode& t, std::vector<Pending>& stack) const;
  /// The smallest squared distance from node `i` to any point of the box (a lower bound of every
  /// squared distance to a node inside it, as computed for the node).
  double box_distance_sq(std::uint32_t i, const Box& box) const;

  const std::vector<Vec3d>& nodes_;
  std::vector<std::uint32_t> order_;    ///< node indices, grouped by leaf
  std::vector<TreeNode> tree_;          ///< tree_[0] is the root
  std::vector<std::int32_t> leaf_of_;   ///< per node: its leaf
  std::vector<char> removed_;
};

}  // namespace reconplan::tsp
