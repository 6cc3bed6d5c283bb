#pragma once
// The proxy's BVH in the compact layout that the CUDA kernels traverse (bvh_traversal.cuh): the
// core's binned-SAH tree (geometry/sah_bvh.h) laid out on the CPU. Needs no CUDA to build, so that
// the layout is tested on machines without a device.
//
// Layout (as Aila & Laine 2009): every inner node stores the boxes of both children, so one
// 64-byte fetch decides which children a ray enters. A child index >= 0 is an inner node; a
// negative index ~first names a leaf holding triangles [first, first + count) of `triangles`.
// Triangles are stored in leaf order as (v0, e1 = v1 - v0, e2 = v2 - v0), with the original
// triangle id in v0's w component (as bits), 48 bytes each.
#include <cstdint>
#include <vector>

#include "reconplan/geometry/mesh.h"

namespace reconplan::cuda {

struct alignas(16) BvhNode {
  float left_lo_x, left_hi_x, left_lo_y, left_hi_y;
  float right_lo_x, right_hi_x, right_lo_y, right_hi_y;
  float left_lo_z, left_hi_z, right_lo_z, right_hi_z;
  std::int32_t left, right;               ///< >= 0 inner node, < 0 ~first triangle of a leaf
  std::int32_t left_count, right_count;   ///< triangles of a leaf child (0 for inner children)
};
static_assert(sizeof(BvhNode) == 64, "BVH nodes must stay 64 bytes");

struct alignas(16) BvhTriangle {
  float v0[3];
  std::uint32_t id;   ///< index in the source mesh
  float e1[3];
  float pad1;
  float e2[3];
  float pad2;
};
static_assert(sizeof(BvhTriangle) == 48, "BVH triangles must stay 48 bytes");

struct DeviceBvhLayout {
  std::vector<BvhNode> nodes;          ///< nodes[0] is the root, always an inner node; empty for an empty mesh
  std::vector<BvhTriangle> triangles;  ///< in leaf order
  int depth = 0;                       ///< longest root-to-leaf path (inner nodes)
  double sah_cost = 0.0;               ///< expected cost per ray, in triangle tests (a traversal step costs one)
};

/// Lays out the mesh's SAH tree. A leaf's boxes hold its triangles' vertices as the kernels rebuild
/// them (v0 + e1, v0 + e2), so that rounding can never cull a triangle.
DeviceBvhLayout layout_device_bvh(const TriangleMesh& mesh);

/// Largest stack a traversal of this BVH needs (depth + 1): kernels check it against theirs.
inline int required_stack_size(const DeviceBvhLayout& bvh) { return bvh.depth + 1; }

}  // namespace reconplan::cuda
