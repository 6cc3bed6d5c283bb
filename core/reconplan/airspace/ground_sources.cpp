#include "reconplan/airspace/ground_sources.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace reconplan {
namespace {

GroundGrid empty_grid(const Vec2d& lo, const Vec2d& hi, double spacing) {
  GroundGrid g;
  g.origin = lo;
  g.spacing = spacing;
  g.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / spacing)) + 1;
  g.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / spacing)) + 1;
  g.heights.assign(static_cast<std::size_t>(g.nx) * g.ny, std::numeric_limits<float>::quiet_NaN());
  return g;
}

/// Nodes without a height (NaN) take the height of the nearest node with one (breadth-first over
/// the 4-neighbourhood from all covered nodes at once: O(nodes)). False if no node has a height.
bool fill_from_nearest(GroundGrid& g) {
  std::queue<std::size_t> frontier;
  for (std::size_t k = 0; k < g.heights.size(); ++k)
    if (std::isfinite(g.heights[k])) frontier.push(k);
  if (frontier.empty()) return false;
  while (!frontier.empty()) {
    const std::size_t k = frontier.front();
    frontier.pop();
    const int i = static_cast<int>(k % g.nx), j = static_cast<int>(k / g.nx);
    for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int a = i + di, b = j + dj;
      if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
      float& h = g.at(a, b);
      if (std::isfinite(h)) continue;
      h = g.heights[k];
      frontier.push(static_cast<std::size_t>(b) * g.nx + a);
    }
  }
  return true;
}

}  // namespace

double ground_grid_spacing(const Vec2d& lo, const Vec2d& hi, double finest_m) {
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  return std::max(finest_m, extent / 1023.0);
}

GroundGrid ground_from_points(const std::vector<Vec3f>& points, const Vec2d& lo, const Vec2d& hi, double spacing,
                              std::string source) {
  GroundGrid g = empty_grid(lo, hi, spacing);
  for (const Vec3f& p : points) {
    if (!p.allFinite()) continue;
    const long i = std::lround((p.x() - lo.x()) / spacing), j = std::lround((p.y() - lo.y()) / spacing);
    if (i < 0 || j < 0 || i >= g.nx || j >= g.ny) continue;
    float& h = g.at(static_cast<int>(i), static_cast<int>(j));
    if (!(h <= p.z())) h = p.z();  // NaN or higher
  }
  if (!fill_from_nearest(g)) return {};
  g.source = std::move(source);
  return g;
}

GroundGrid ground_from_triangles(const TriangleMesh& mesh, const std::vector<std::size_t>& triangles, const Vec2d& lo,
                                 const Vec2d& hi, double spacing, std::string source) {
  GroundGrid g = empty_grid(lo, hi, spacing);
  for (std::size_t t : triangles) {
    if (t >= mesh.triangles.size()) continue;
    const Vec3i& tri = mesh.triangles[t];
    const Vec3d a = mesh.vertices[tri[0]].cast<double>(), b = mesh.vertices[tri[1]].cast<double>(),
                c = mesh.vertices[tri[2]].cast<double>();
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (!(std::abs(det) > 1e-12)) continue;  // vertical or degenerate: no height of its own over (x, y)
    const double min_x = std::min({a.x(), b.x(), c.x()}), max_x = std::max({a.x(), b.x(), c.x()});
    const double min_y = std::min({a.y(), b.y(), c.y()}), max_y = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, static_cast<int>(std::ceil((min_x - lo.x()) / spacing)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((max_x - lo.x()) / spacing)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((min_y - lo.y()) / spacing)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((max_y - lo.y()) / spacing)));
    constexpr double kEdge = -1e-9;  // nodes exactly on a shared edge belong to both triangles
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x = lo.x() + i * spacing, y = lo.y() + j * spacing;
        const double u = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
        const double v = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
        if (u < kEdge || v < kEdge || u + v > 1.0 - kEdge) continue;
        const float z = static_cast<float>(a.z() + u * (b.z() - a.z()) + v * (c.z() - a.z()));
        float& h = g.at(i, j);
        if (!(h <= z)) h = z;
      }
  }
  if (!fill_from_nearest(g)) return {};
  g.source = std::move(source);
  return g;
}

}  // namespace reconplan
