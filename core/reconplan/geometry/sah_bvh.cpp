// Binned-SAH bounding volume hierarchy over triangles (Wald 2007, "On fast construction of
// SAH-based bounding volume hierarchies"): the project's one BVH builder (see sah_bvh.h).
#include "reconplan/geometry/sah_bvh.h"

#include <algorithm>
#include <array>
#include <limits>

namespace reconplan {
namespace {

constexpr int kBins = 16;
constexpr std::uint32_t kMaxLeafSize = 8;    // larger leaves are always split
constexpr std::uint32_t kMinSplitSize = 3;   // smaller ranges are always leaves
constexpr int kMaxSahDepth = 48;             // deeper, splits are by median: depth stays bounded

float box_area(const Box3f& box) {
  if (box.isEmpty()) return 0.0f;
  const Vec3f e = box.sizes();
  return 2.0f * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
}

}  // namespace

SahBvhTree build_sah_bvh(const TriangleMesh& mesh) {
  SahBvhTree tree;
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  if (n == 0) return tree;

  std::vector<Box3f> boxes(n);
  std::vector<Vec3f> centroids(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Vec3i& t = mesh.triangles[i];
    boxes[i].setEmpty();
    for (int k = 0; k < 3; ++k) boxes[i].extend(mesh.vertices[t[k]]);
    centroids[i] = boxes[i].center();
  }
  std::vector<std::uint32_t>& order = tree.order;
  order.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  tree.nodes.reserve(2 * static_cast<std::size_t>(n));

  struct Task {
    std::uint32_t begin, end;
    std::int64_t right_of;  // the parent whose `first` must point here, -1 for a left child
    int depth;
  };
  std::vector<Task> tasks{{0, n, -1, 0}};
  while (!tasks.empty()) {
    const Task task = tasks.back();
    tasks.pop_back();
    const auto index = static_cast<std::uint32_t>(tree.nodes.size());
    if (task.right_of >= 0) tree.nodes[task.right_of].first = index;

    Box3f box, centroid_box;
    box.setEmpty();
    centroid_box.setEmpty();
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
      box.extend(boxes[order[i]]);
      centroid_box.extend(centroids[order[i]]);
    }
    tree.nodes.push_back({box, task.begin, task.end - task.begin});
    const std::uint32_t count = task.end - task.begin;
    const Vec3f extent = centroid_box.sizes();
    if (count < kMinSplitSize || extent.maxCoeff() <= 0.0f) continue;  // leaf

    // Evaluate kBins-1 candidate planes per axis (cost = area·count of both sides), binning all
    // three axes in one pass over the triangles.
    int best_axis = -1, best_split = 0;
    float best_cost = std::numeric_limits<float>::infinity();
    if (task.depth < kMaxSahDepth) {
      std::array<std::array<Box3f, kBins>, 3> bin_boxes;
      std::array<std::array<std::uint32_t, kBins>, 3> bin_counts{};
      for (auto& axis_boxes : bin_boxes) {
        for (Box3f& b : axis_boxes) b.setEmpty();
      }
      Vec3f scale;
      for (int axis = 0; axis < 3; ++axis) scale[axis] = extent[axis] > 0.0f ? kBins / extent[axis] : 0.0f;
      for (std::uint32_t i = task.begin; i < task.end; ++i) {
        const std::uint32_t t = order[i];
        for (int axis = 0; axis < 3; ++axis) {
          const int bin = std::min(
              kBins - 1, static_cast<int>((centroids[t][axis] - centroid_box.min()[axis]) * scale[axis]));
          bin_boxes[axis][bin].extend(boxes[t]);
          ++bin_counts[axis][bin];
        }
      }
      for (int axis = 0; axis < 3; ++axis) {
        if (extent[axis] <= 0.0f) continue;
        std::array<float, kBins> right_cost{};
        Box3f sweep;
        sweep.setEmpty();
        std::uint32_t sweep_count = 0;
        for (int b = kBins - 1; b > 0; --b) {
          sweep.extend(bin_boxes[axis][b]);
          sweep_count += bin_counts[axis][b];
          right_cost[b] = box_area(sweep) * static_cast<float>(sweep_count);
        }
        sweep.setEmpty();
        sweep_count = 0;
        for (int b = 0; b < kBins - 1; ++b) {
          sweep.extend(bin_boxes[axis][b]);
          sweep_count += bin_counts[axis][b];
          if (sweep_count == 0 || sweep_count == count) continue;
          const float cost = box_area(sweep) * static_cast<float>(sweep_count) + right_cost[b + 1];
          if (cost < best_cost) {
            best_cost = cost;
            best_axis = axis;
            best_split = b;
          }
        }
      }
    }

    const float leaf_cost = box_area(box) * static_cast<float>(count);
    if (best_axis >= 0 && count <= kMaxLeafSize && best_cost >= leaf_cost) continue;  // leaf

    std::uint32_t middle = task.begin;
    if (best_axis >= 0) {
      const float scale = kBins / extent[best_axis];
      const float lo = centroid_box.min()[best_axis];
      middle = static_cast<std::uint32_t>(
          std::partition(order.begin() + task.begin, order.begin() + task.end,
                         [&](std::uint32_t t) {
                           const int bin = std::min(
                               kBins - 1,
                               static_cast<int>((centroids[t][best_axis] - lo) * scale));
                           return bin <= best_split;
                         }) -
          order.begin());
    }
    if (middle == task.begin || middle == task.end) {
      // No usable SAH plane (or too deep): split at the median of the widest centroid axis.
      int axis = 0;
      extent.maxCoeff(&axis);
      middle = task.begin + count / 2;
      std::nth_element(order.begin() + task.begin, order.begin() + middle,
                       order.begin() + task.end, [&](std::uint32_t x, std::uint32_t y) {
                         return centroids[x][axis] < centroids[y][axis];
                       });
    }
    tree.nodes.back().count = 0;
    tasks.push_back({middle, task.end, static_cast<std::int64_t>(index), task.depth + 1});
    tasks.push_back({task.begin, middle, -1, task.depth + 1});
  }

  return tree;
}

}  // namespace reconplan
