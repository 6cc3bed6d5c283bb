#include "bvh_layout.h"

#include <algorithm>
#include <limits>

#include "reconplan/geometry/sah_bvh.h"

namespace reconplan::cuda {
namespace {

struct Box {
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                 std::numeric_limits<float>::lowest()};

  void grow(const Box& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  }
  void grow(const float p[3]) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  float half_area() const {
    if (!(lo[0] <= hi[0])) return 0.0f;
    const float dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
    return dx * dy + dy * dz + dz * dx;
  }
};

struct Child {
  std::int32_t code = 0;   ///< node index or ~first triangle
  std::int32_t count = 0;  ///< triangles of a leaf, 0 for an inner node
  Box box;                 ///< stays empty (inverted, missed by every slab test) for an empty leaf
};

class Layout {
 public:
  Layout(const TriangleMesh& mesh, const SahBvhTree& tree) : mesh_(mesh), tree_(tree) {}

  DeviceBvhLayout run() {
    if (tree_.nodes.empty()) return std::move(out_);
    const Vec3f e = tree_.nodes[0].box.sizes();
    root_area_ = std::max(e.x() * e.y() + e.y() * e.z() + e.z() * e.x(), std::numeric_limits<float>::min());
    // The root must be an inner node (kernels start by reading nodes[0]).
    out_.nodes.emplace_back();
    Child left, right;
    const SahBvhNode& root = tree_.nodes[0];
    if (root.count > 0) {
      left = leaf(root, 1);
      right.code = ~static_cast<std::int32_t>(0);  // an empty leaf with an empty box: never entered
    } else {
      left = child(1, 1);
      right = child(root.first, 1);
    }
    fill_node(0, left, right);
    out_.sah_cost += 1.0;
    return std::move(out_);
  }

 private:
  Child child(std::uint32_t index, int depth) {
    const SahBvhNode& n = tree_.nodes[index];
    if (n.count > 0) return leaf(n, depth);
    const auto node = static_cast<std::int32_t>(out_.nodes.size());
    out_.nodes.emplace_back();
    const Child left = child(index + 1, depth + 1);
    const Child right = child(n.first, depth + 1);
    fill_node(node, left, right);
    Child c;
    c.code = node;
    c.box = left.box;
    c.box.grow(right.box);
    out_.sah_cost += c.box.half_area() / root_area_;
    return c;
  }

  Child leaf(const SahBvhNode& n, int depth) {
    out_.depth = std::max(out_.depth, depth);
    Child leaf;
    leaf.code = ~static_cast<std::int32_t>(out_.triangles.size());
    leaf.count = static_cast<std::int32_t>(n.count);
    for (std::uint32_t k = n.first; k < n.first + n.count; ++k) {
      const std::uint32_t t = tree_.order[k];
      const Vec3i& tri = mesh_.triangles[t];
      const Vec3f& a = mesh_.vertices[tri[0]];
      const Vec3f e1 = mesh_.vertices[tri[1]] - a;
      const Vec3f e2 = mesh_.vertices[tri[2]] - a;
      BvhTriangle out{};
      float b[3], c[3];
      for (int i = 0; i < 3; ++i) {
        out.v0[i] = a[i];
        out.e1[i] = e1[i];
        out.e2[i] = e2[i];
        b[i] = a[i] + e1[i];  // the vertices as the kernels rebuild them (rounding may move them by an ulp)
        c[i] = a[i] + e2[i];
      }
      for (int v = 0; v < 3; ++v) leaf.box.grow(mesh_.vertices[tri[v]].data());
      leaf.box.grow(b);
      leaf.box.grow(c);
      out.id = t;
      out_.triangles.push_back(out);
    }
    out_.sah_cost += leaf.box.half_area() / root_area_ * static_cast<double>(leaf.count);
    return leaf;
  }

  void fill_node(std::int32_t index, const Child& left, const Child& right) {
    BvhNode& node = out_.nodes[index];
    // An empty box is stored inverted (lo > hi) so that every slab test misses it.
    node.left_lo_x = left.box.lo[0];  node.left_hi_x = left.box.hi[0];
    node.left_lo_y = left.box.lo[1];  node.left_hi_y = left.box.hi[1];
    node.left_lo_z = left.box.lo[2];  node.left_hi_z = left.box.hi[2];
    node.right_lo_x = right.box.lo[0]; node.right_hi_x = right.box.hi[0];
    node.right_lo_y = right.box.lo[1]; node.right_hi_y = right.box.hi[1];
    node.right_lo_z = right.box.lo[2]; node.right_hi_z = right.box.hi[2];
    node.left = left.code;
    node.right = right.code;
    node.left_count = left.count;
    node.right_count = right.count;
  }

  const TriangleMesh& mesh_;
  const SahBvhTree& tree_;
  DeviceBvhLayout out_;
  float root_area_ = 1.0f;
};

}  // namespace

DeviceBvhLayout layout_device_bvh(const TriangleMesh& mesh) {
  const SahBvhTree tree = build_sah_bvh(mesh);
  return Layout(mesh, tree).run();
}

}  // namespace reconplan::cuda
