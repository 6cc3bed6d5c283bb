#include "sah_bvh.h"

#include <algorithm>
#include <cstring>
#include <limits>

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
  bool valid() const { return lo[0] <= hi[0]; }
  float half_area() const {
    if (!valid()) return 0.0f;
    const float dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
    return dx * dy + dy * dz + dz * dx;
  }
};

struct Child {
  std::int32_t code = 0;   ///< node index or ~first triangle
  std::int32_t count = 0;  ///< triangles of a leaf, 0 for an inner node
  Box box;
};

class Builder {
 public:
  Builder(const TriangleMesh& mesh, const SahBvhOptions& options) : mesh_(mesh), options_(options) {
    const std::size_t n = mesh.num_triangles();
    boxes_.resize(n);
    centroids_.resize(n * 3);
    order_.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
      const Vec3i& tri = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) boxes_[t].grow(mesh.vertices[tri[k]].data());
      for (int a = 0; a < 3; ++a) centroids_[t * 3 + a] = 0.5f * (boxes_[t].lo[a] + boxes_[t].hi[a]);
      order_[t] = static_cast<std::uint32_t>(t);
    }
  }

  SahBvh build() {
    SahBvh bvh;
    const std::size_t n = mesh_.num_triangles();
    if (n == 0) return bvh;
    bvh_ = &bvh;
    bvh.nodes.reserve(n);  // at most n - 1 inner nodes, plus a root above a single leaf
    bvh.triangles.reserve(n);
    Box all;
    for (const Box& b : boxes_) all.grow(b);
    root_area_ = std::max(all.half_area(), std::numeric_limits<float>::min());

    // The root must be an inner node (kernels start by reading nodes[0]): reserve its slot.
    bvh.nodes.emplace_back();
    const Split split = n > 1 ? find_split(0, n, all) : Split{};
    Child left, right;
    if (split.axis < 0 && n <= static_cast<std::size_t>(options_.max_leaf_size)) {
      left = emit_leaf(0, n);
      right.code = ~static_cast<std::int32_t>(0);  // an empty leaf with an empty box: never entered
    } else {
      const std::size_t mid = partition(0, n, split);
      left = emit(0, mid, 1);
      right = emit(mid, n, 1);
    }
    fill_node(0, left, right);
    bvh.sah_cost += options_.traversal_cost;
    return bvh;
  }

 private:
  struct Split {
    int axis = -1;       ///< -1: no SAH split (identical centroids or not worth it)
    int bin = 0;         ///< bins [0, bin] go left
    float cost = std::numeric_limits<float>::max();
    float lo = 0.0f, scale = 0.0f;   ///< centroid → bin mapping of the chosen axis
  };

  int bin_of(std::uint32_t t, int axis, float lo, float scale) const {
    const int b = static_cast<int>((centroids_[t * 3 + axis] - lo) * scale);
    return std::clamp(b, 0, options_.bins - 1);
  }

  Split find_split(std::size_t begin, std::size_t end, const Box& bounds) const {
    Box centroid_box;
    for (std::size_t i = begin; i < end; ++i) centroid_box.grow(&centroids_[order_[i] * 3]);
    const int bins = options_.bins;
    std::vector<Box> bin_box(bins);
    std::vector<std::size_t> bin_count(bins);
    std::vector<float> right_area(bins);
    std::vector<std::size_t> right_count(bins);
    Split best;
    const float parent_area = std::max(bounds.half_area(), std::numeric_limits<float>::min());
    for (int axis = 0; axis < 3; ++axis) {
      const float extent = centroid_box.hi[axis] - centroid_box.lo[axis];
      if (!(extent > 0.0f)) continue;
      const float scale = bins / extent * (1.0f - 1e-6f);
      std::fill(bin_box.begin(), bin_box.end(), Box{});
      std::fill(bin_count.begin(), bin_count.end(), 0);
      for (std::size_t i = begin; i < end; ++i) {
        const std::uint32_t t = order_[i];
        const int b = bin_of(t, axis, centroid_box.lo[axis], scale);
        bin_box[b].grow(boxes_[t]);
        ++bin_count[b];
      }
      Box acc;
      std::size_t count = 0;
      for (int b = bins - 1; b > 0; --b) {
        acc.grow(bin_box[b]);
        count += bin_count[b];
        right_area[b] = acc.half_area();
        right_count[b] = count;
      }
      acc = Box{};
      count = 0;
      for (int b = 0; b < bins - 1; ++b) {
        acc.grow(bin_box[b]);
        count += bin_count[b];
        if (count == 0 || right_count[b + 1] == 0) continue;
        const float cost = options_.traversal_cost +
                           (acc.half_area() * static_cast<float>(count) +
                            right_area[b + 1] * static_cast<float>(right_count[b + 1])) /
                               parent_area;
        if (cost < best.cost) {
          best.axis = axis;
          best.bin = b;
          best.cost = cost;
          best.lo = centroid_box.lo[axis];
          best.scale = scale;
        }
      }
    }
    return best;
  }

  std::size_t partition(std::size_t begin, std::size_t end, const Split& split) {
    if (split.axis < 0) return begin + (end - begin) / 2;  // identical centroids: halve by index
    const auto mid = std::partition(order_.begin() + begin, order_.begin() + end, [&](std::uint32_t t) {
      return bin_of(t, split.axis, split.lo, split.scale) <= split.bin;
    });
    return static_cast<std::size_t>(mid - order_.begin());
  }

  Child emit_leaf(std::size_t begin, std::size_t end) {
    Child leaf;
    leaf.code = ~static_cast<std::int32_t>(bvh_->triangles.size());
    leaf.count = static_cast<std::int32_t>(end - begin);
    Box& box = leaf.box;
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t t = order_[i];
      box.grow(boxes_[t]);
      const Vec3i& tri = mesh_.triangles[t];
      const Vec3f& a = mesh_.vertices[tri[0]];
      const Vec3f e1 = mesh_.vertices[tri[1]] - a;
      const Vec3f e2 = mesh_.vertices[tri[2]] - a;
      BvhTriangle out{};
      float b[3], c[3];
      for (int k = 0; k < 3; ++k) {
        out.v0[k] = a[k];
        out.e1[k] = e1[k];
        out.e2[k] = e2[k];
        b[k] = a[k] + e1[k];  // the vertices as the kernels rebuild them (rounding may move them by an ulp)
        c[k] = a[k] + e2[k];
      }
      box.grow(b);
      box.grow(c);
      out.id = t;
      bvh_->triangles.push_back(out);
    }
    bvh_->sah_cost += box.half_area() / root_area_ * static_cast<double>(leaf.count);
    return leaf;
  }

  Child emit(std::size_t begin, std::size_t end, int depth) {
    Box bounds;
    for (std::size_t i = begin; i < end; ++i) bounds.grow(boxes_[order_[i]]);
    const std::size_t n = end - begin;
    const Split split = n > 1 ? find_split(begin, end, bounds) : Split{};
    const auto max_leaf = static_cast<std::size_t>(options_.max_leaf_size);
    if (n == 1 || (n <= max_leaf && (split.axis < 0 || split.cost >= static_cast<float>(n)))) {
      bvh_->depth = std::max(bvh_->depth, depth);
      return emit_leaf(begin, end);
    }
    const std::size_t mid = partition(begin, end, split);
    const auto index = static_cast<std::int32_t>(bvh_->nodes.size());
    bvh_->nodes.emplace_back();
    bvh_->sah_cost += bounds.half_area() / root_area_ * options_.traversal_cost;
    const Child left = emit(begin, mid, depth + 1);
    const Child right = emit(mid, end, depth + 1);
    fill_node(index, left, right);
    Child c;
    c.code = index;
    c.box = left.box;  // the children's boxes (which hold the vertices as rebuilt from v0 + e)
    c.box.grow(right.box);
    return c;
  }

  void fill_node(std::int32_t index, const Child& left, const Child& right) {
    BvhNode& node = bvh_->nodes[index];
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
  SahBvhOptions options_;
  std::vector<Box> boxes_;
  std::vector<float> centroids_;
  std::vector<std::uint32_t> order_;
  SahBvh* bvh_ = nullptr;
  float root_area_ = 1.0f;
};

}  // namespace

SahBvh build_sah_bvh(const TriangleMesh& mesh, const SahBvhOptions& options) {
  return Builder(mesh, options).build();
}

}  // namespace reconplan::cuda
