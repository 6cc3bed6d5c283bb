#include "reconplan/pipeline/planning_surface.h"

#include <cmath>
#include <vector>

namespace reconplan {

TriangleMesh height_map_planning_surface(const TriangleMesh& proxy) {
  const Box3f box = bounding_box(proxy);
  // Within a millimetre of a bounding plane counts as lying in it (coordinates are metres).
  constexpr float kPlaneTolerance = 1e-3f;
  auto on_border_plane = [&](const Vec3i& t, int axis, float value) {
    for (int k = 0; k < 3; ++k) {
      if (std::abs(proxy.vertices[static_cast<std::size_t>(t[k])][axis] - value) > kPlaneTolerance) return false;
    }
    return true;
  };

  TriangleMesh surface;
  std::vector<int> remap(proxy.vertices.size(), -1);
  for (std::size_t i = 0; i < proxy.triangles.size(); ++i) {
    const Vec3i& t = proxy.triangles[i];
    const Vec3f n = triangle_normal(proxy, i);
    const bool bottom = n.z() < -0.5f;
    const bool skirt = (n.x() < -0.9f && on_border_plane(t, 0, box.min().x())) ||
                       (n.x() > 0.9f && on_border_plane(t, 0, box.max().x())) ||
                       (n.y() < -0.9f && on_border_plane(t, 1, box.min().y())) ||
                       (n.y() > 0.9f && on_border_plane(t, 1, box.max().y()));
    if (bottom || skirt) continue;
    Vec3i mapped;
    for (int k = 0; k < 3; ++k) {
      int& slot = remap[static_cast<std::size_t>(t[k])];
      if (slot < 0) {
        slot = static_cast<int>(surface.vertices.size());
        surface.vertices.push_back(proxy.vertices[static_cast<std::size_t>(t[k])]);
      }
      mapped[k] = slot;
    }
    surface.triangles.push_back(mapped);
  }
  return surface;
}

namespace {

bool is_height_map_proxy(const proxy::ProxyOptions& options) {
  return options.remesh || options.source == proxy::ProxySource::NadirCapture ||
         options.source == proxy::ProxySource::PointCloud || options.source == proxy::ProxySource::Dsm;
}

}  // namespace

TriangleMesh planning_surface(const proxy::Proxy& proxy, const proxy::ProxyOptions& options) {
  return is_height_map_proxy(options) ? height_map_planning_surface(proxy.mesh) : proxy.mesh;
}

std::vector<std::uint8_t> planning_targets(const proxy::Proxy& proxy, const proxy::ProxyOptions& options) {
  // A height-map proxy has no object types; a mesh used as is keeps its triangles' order.
  return is_height_map_proxy(options) ? std::vector<std::uint8_t>{} : proxy.target_triangles;
}

void restrict_to_area(SampleSelection& selection, const proxy::AreaOfInterest& area) {
  if (area.empty()) return;
  selection.area_bounds = area.bounds();
  selection.inside_area = [&area](const Vec2d& xy) { return area.contains(xy); };
}

void restrict_to_area(NetworkArea& network, const proxy::AreaOfInterest& area) {
  if (area.empty()) return;
  const Eigen::AlignedBox2d box = area.bounds();
  network.bounds = Box3d(Vec3d(box.min().x(), box.min().y(), network.bounds.min().z()),
                         Vec3d(box.max().x(), box.max().y(), network.bounds.max().z()));
  network.inside = [&area](const Vec2d& xy) { return area.contains(xy); };
}

}  // namespace reconplan
