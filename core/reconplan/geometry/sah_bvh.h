#pragma once
// The project's one bounding volume hierarchy builder: binned SAH over triangles (Wald 2007),
// splitting at the median of the widest centroid axis where no SAH plane helps or the tree is
// deeper than 48 levels (so depth stays below 48 + log2(number of triangles)). TriangleBvh (the
// core's geometric queries) and the cuda backend's device BVH (its own traversal layout) both
// take their tree from it.
#include <cstdint>
#include <vector>

#include "reconplan/geometry/mesh.h"

namespace reconplan {

struct SahBvhNode {
  Box3f box;             ///< exact float bounds of the node's triangles
  std::uint32_t first;   ///< leaf: first index into SahBvhTree::order; inner node: the right child
  std::uint32_t count;   ///< triangles of a leaf, 0 for an inner node (its left child follows it)
};

/// Nodes depth first from the root, nodes[0]; a leaf holds the triangles order[first, first + count).
struct SahBvhTree {
  std::vector<SahBvhNode> nodes;     ///< empty for a mesh without triangles
  std::vector<std::uint32_t> order;  ///< triangle ids of the mesh in leaf order
};

/// Builds the tree. The mesh's indices must be valid (validate_mesh); degenerate triangles are kept.
SahBvhTree build_sah_bvh(const TriangleMesh& mesh);

}  // namespace reconplan
