// The cuda backend's CPU-side structures, tested without a GPU: the layout of the core's SAH tree
// that the kernels traverse (every triangle in exactly one leaf, boxes that contain their subtrees, closest hits
// equal to brute force when the layout is walked on the host) and the Morton sample clusters.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "reconplan/geometry/samples.h"
#include "bvh_layout.h"
#include "sample_clusters.h"

namespace reconplan::cuda {
namespace {

TriangleMesh random_soup(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-20.0f, 20.0f), off(-1.5f, 1.5f);
  TriangleMesh m;
  for (int t = 0; t < n; ++t) {
    const Vec3f c(pos(rng), pos(rng), pos(rng) * 0.3f);
    for (int k = 0; k < 3; ++k) m.vertices.push_back(c + Vec3f(off(rng), off(rng), off(rng)));
    m.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
  }
  return m;
}

struct Box {
  float lo[3], hi[3];
  bool contains(const Vec3f& p) const {
    for (int a = 0; a < 3; ++a)
      if (p[a] < lo[a] || p[a] > hi[a]) return false;
    return true;
  }
};

Box left_box(const BvhNode& n) {
  return {{n.left_lo_x, n.left_lo_y, n.left_lo_z}, {n.left_hi_x, n.left_hi_y, n.left_hi_z}};
}
Box right_box(const BvhNode& n) {
  return {{n.right_lo_x, n.right_lo_y, n.right_lo_z}, {n.right_hi_x, n.right_hi_y, n.right_hi_z}};
}

// Collects the triangles below a child and checks that its box contains all their vertices.
void collect(const DeviceBvhLayout& bvh, std::int32_t child, std::int32_t count, const Box& box, std::vector<int>& seen,
             int depth, int& max_depth) {
  if (child < 0) {
    for (std::int32_t k = 0; k < count; ++k) {
      const BvhTriangle& t = bvh.triangles[~child + k];
      ++seen[t.id];
      const Vec3f v0(t.v0[0], t.v0[1], t.v0[2]);
      EXPECT_TRUE(box.contains(v0));
      EXPECT_TRUE(box.contains(v0 + Vec3f(t.e1[0], t.e1[1], t.e1[2])));
      EXPECT_TRUE(box.contains(v0 + Vec3f(t.e2[0], t.e2[1], t.e2[2])));
    }
    return;
  }
  max_depth = std::max(max_depth, depth);
  const BvhNode& n = bvh.nodes[child];
  const Box l = left_box(n), r = right_box(n);
  for (int a = 0; a < 3; ++a) {  // children lie inside their parent's box
    if (n.left_count || n.left >= 0) {
      EXPECT_TRUE(l.lo[a] >= box.lo[a] && l.hi[a] <= box.hi[a]);
    }
    if (n.right_count || n.right >= 0) {
      EXPECT_TRUE(r.lo[a] >= box.lo[a] && r.hi[a] <= box.hi[a]);
    }
  }
  collect(bvh, n.left, n.left_count, l, seen, depth + 1, max_depth);
  collect(bvh, n.right, n.right_count, r, seen, depth + 1, max_depth);
}

TEST(DeviceBvhLayout, EveryTriangleInExactlyOneLeafInsideItsBoxes) {
  const TriangleMesh mesh = random_soup(3000, 3);
  const DeviceBvhLayout bvh = layout_device_bvh(mesh);
  ASSERT_FALSE(bvh.nodes.empty());
  ASSERT_EQ(bvh.triangles.size(), mesh.num_triangles());
  std::vector<int> seen(mesh.num_triangles(), 0);
  const float inf = std::numeric_limits<float>::infinity();
  const Box all{{-inf, -inf, -inf}, {inf, inf, inf}};
  int max_depth = 0;
  collect(bvh, 0, 0, all, seen, 0, max_depth);
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_LE(required_stack_size(bvh), 64);
  EXPECT_EQ(max_depth + 1, bvh.depth);  // the deepest leaf hangs below the deepest inner node
  EXPECT_GT(bvh.sah_cost, 0.0);
  // SAH keeps the expected work per ray far below testing every triangle.
  EXPECT_LT(bvh.sah_cost, 0.05 * mesh.num_triangles());
}

TEST(DeviceBvhLayout, SingleTriangleAndEmptyMesh) {
  EXPECT_TRUE(layout_device_bvh(TriangleMesh{}).nodes.empty());
  const DeviceBvhLayout one = layout_device_bvh(random_soup(1, 1));
  ASSERT_EQ(one.nodes.size(), 1u);
  EXPECT_LT(one.nodes[0].left, 0);
  EXPECT_EQ(one.nodes[0].left_count, 1);
  EXPECT_EQ(one.nodes[0].right_count, 0);
}

// Host walk of the device layout (same encoding as bvh_traversal.cuh), in double.
double closest_hit(const DeviceBvhLayout& bvh, const Vec3d& o, const Vec3d& d, std::uint32_t& id) {
  double best = std::numeric_limits<double>::infinity();
  auto test_leaf = [&](std::int32_t child, std::int32_t count) {
    for (std::int32_t k = 0; k < count; ++k) {
      const BvhTriangle& t = bvh.triangles[~child + k];
      const Vec3d v0(t.v0[0], t.v0[1], t.v0[2]), e1(t.e1[0], t.e1[1], t.e1[2]), e2(t.e2[0], t.e2[1], t.e2[2]);
      const Vec3d p = d.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-20) continue;
      const Vec3d s = o - v0;
      const double u = s.dot(p) / det;
      const Vec3d q = s.cross(e1);
      const double v = d.dot(q) / det, w = e2.dot(q) / det;
      if (u >= 0 && v >= 0 && u + v <= 1 && w > 0 && w < best) best = w, id = t.id;
    }
  };
  auto slab = [&](const Box& b) {
    double t0 = 0, t1 = best;
    for (int a = 0; a < 3; ++a) {
      const double inv = 1.0 / d[a];
      double n = (b.lo[a] - o[a]) * inv, f = (b.hi[a] - o[a]) * inv;
      if (n > f) std::swap(n, f);
      t0 = std::max(t0, n), t1 = std::min(t1, f);
    }
    return t0 <= t1;
  };
  std::vector<std::int32_t> stack{0};
  while (!stack.empty()) {
    const BvhNode& n = bvh.nodes[stack.back()];
    stack.pop_back();
    if (slab(left_box(n))) n.left < 0 ? test_leaf(n.left, n.left_count) : stack.push_back(n.left);
    if (slab(right_box(n))) n.right < 0 ? test_leaf(n.right, n.right_count) : stack.push_back(n.right);
  }
  return best;
}

TEST(DeviceBvhLayout, HostWalkOfTheLayoutFindsTheBruteForceClosestHit) {
  const TriangleMesh mesh = random_soup(800, 5);
  const DeviceBvhLayout bvh = layout_device_bvh(mesh);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-25.0, 25.0);
  int hits = 0;
  for (int r = 0; r < 300; ++r) {
    const Vec3d o(u(rng), u(rng), 30.0), target(u(rng) * 0.6, u(rng) * 0.6, 0.0);
    const Vec3d d = (target - o).normalized();
    std::uint32_t id = 0;
    const double t = closest_hit(bvh, o, d, id);
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3i& tri : mesh.triangles) {
      const Vec3d v0 = mesh.vertices[tri[0]].cast<double>();
      const Vec3d e1 = mesh.vertices[tri[1]].cast<double>() - v0, e2 = mesh.vertices[tri[2]].cast<double>() - v0;
      const Vec3d p = d.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-20) continue;
      const Vec3d s = o - v0;
      const double uu = s.dot(p) / det;
      const Vec3d q = s.cross(e1);
      const double vv = d.dot(q) / det, w = e2.dot(q) / det;
      if (uu >= 0 && vv >= 0 && uu + vv <= 1 && w > 0) best = std::min(best, w);
    }
    if (std::isinf(best)) {
      EXPECT_TRUE(std::isinf(t));
    } else {
      ++hits;
      EXPECT_NEAR(t, best, 1e-4 * best);
    }
  }
  EXPECT_GT(hits, 30);  // the rays do hit the soup: the comparison is not vacuous
}

TEST(SampleClusters, PermutationAndBoxesCoverEverySample) {
  const TriangleMesh mesh = random_soup(400, 11);
  const SampleSet samples = sample_surface(mesh, 2.0, 3);
  ASSERT_GT(samples.size(), 200u);
  const SampleClusters c = build_sample_clusters(samples);
  ASSERT_EQ(c.external_of_internal.size(), samples.size());
  std::vector<int> seen(samples.size(), 0);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ++seen[c.external_of_internal[k]];
    EXPECT_EQ(c.internal_of_external[c.external_of_internal[k]], k);
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  std::size_t covered = 0;
  for (std::size_t q = 0; q < c.num_clusters(); ++q) {
    EXPECT_LE(c.count[q], kClusterSize);
    EXPECT_EQ(c.first[q], covered);
    for (std::uint32_t k = c.first[q]; k < c.first[q] + c.count[q]; ++k) {
      const Vec3f& p = samples.positions[c.external_of_internal[k]];
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(p[a], c.box_lo[3 * q + a]);
        EXPECT_LE(p[a], c.box_hi[3 * q + a]);
      }
    }
    covered += c.count[q];
  }
  EXPECT_EQ(covered, samples.size());
  // Deterministic: the same samples give the same order.
  EXPECT_EQ(build_sample_clusters(samples).external_of_internal, c.external_of_internal);
}

}  // namespace
}  // namespace reconplan::cuda
