#include "reconplan/proxy/height_map_raster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "reconplan/util/error.h"

namespace reconplan::proxy {

HeightMap grid_covering(const Vec2d& min_xy, const Vec2d& max_xy, double cell, std::int64_t max_cells,
                        const std::string& what) {
  const Vec2d extent = max_xy - min_xy;
  if (!min_xy.allFinite() || !max_xy.allFinite() || !(extent.x() > 0) || !(extent.y() > 0)) {
    std::ostringstream msg;
    msg << what << ": the data covers no area (extent " << extent.x() << " m x " << extent.y()
        << " m); a height map needs data spread over x and y";
    throw InputError(msg.str());
  }
  if (!(cell > 0) || !std::isfinite(cell))
    throw InputError(what + ": cell size must be positive, got " + std::to_string(cell));
  const double w = std::floor((extent.x() + 0.5 * cell) / cell) + 1, h = std::floor((extent.y() + 0.5 * cell) / cell) + 1;
  if (w * h > static_cast<double>(max_cells)) {
    std::ostringstream msg;
    msg << what << ": a height map of " << extent.x() << " m x " << extent.y() << " m at " << cell
        << " m cells needs " << static_cast<long long>(w * h) << " cells, more than max_cells = " << max_cells
        << "; set a larger cell_size_m (at least "
        << std::sqrt(extent.x() * extent.y() / static_cast<double>(max_cells)) << " m) or raise max_cells";
    throw InputError(msg.str());
  }
  return HeightMap(static_cast<int>(w), static_cast<int>(h), cell, min_xy - Vec2d::Constant(0.5 * cell));
}

void rasterize_points_max(HeightMap& map, const std::vector<Vec3f>& points) {
  for (const Vec3f& p : points) {
    if (!p.allFinite()) continue;
    const int i = map.column_of(p.x()), j = map.row_of(p.y());
    if (!map.inside(i, j)) continue;
    float& z = map.at(i, j);
    if (!(z >= p.z())) z = p.z();  // also replaces NaN
  }
}

namespace {

/// Sutherland–Hodgman clipping of a convex polygon against one axis-aligned half plane.
void clip(std::vector<Vec3d>& poly, std::vector<Vec3d>& scratch, int axis, double bound, bool keep_below) {
  scratch.clear();
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3d& a = poly[k];
    const Vec3d& b = poly[(k + 1) % n];
    const double da = keep_below ? bound - a[axis] : a[axis] - bound;
    const double db = keep_below ? bound - b[axis] : b[axis] - bound;
    if (da >= 0) scratch.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      Vec3d p = a + t * (b - a);
      p[axis] = bound;
      scratch.push_back(p);
    }
  }
  poly.swap(scratch);
}

}  // namespace

void rasterize_mesh_max(HeightMap& map, const TriangleMesh& mesh, double inset) {
  const double c = map.cell_size, e = inset * c;
  std::vector<Vec3d> poly, scratch;
  for (const Vec3i& t : mesh.triangles) {
    const Vec3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                d = mesh.vertices[t[2]].cast<double>();
    const Vec3d lo = a.cwiseMin(b).cwiseMin(d), hi = a.cwiseMax(b).cwiseMax(d);
    // Cells whose (inset) closed squares can touch the triangle's box.
    const int i0 = std::max(0, static_cast<int>(std::floor((lo.x() - map.origin.x() - e) / c)) - 1);
    const int i1 = std::min(map.width - 1, static_cast<int>(std::floor((hi.x() - map.origin.x() + e) / c)) + 1);
    const int j0 = std::max(0, static_cast<int>(std::floor((lo.y() - map.origin.y() - e) / c)) - 1);
    const int j1 = std::min(map.height - 1, static_cast<int>(std::floor((hi.y() - map.origin.y() + e) / c)) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x0 = map.origin.x() + i * c + e, x1 = map.origin.x() + (i + 1) * c - e;
        const double y0 = map.origin.y() + j * c + e, y1 = map.origin.y() + (j + 1) * c - e;
        if (hi.x() < x0 || lo.x() > x1 || hi.y() < y0 || lo.y() > y1) continue;
        float& cell_z = map.at(i, j);
        if (cell_z >= hi.z()) continue;  // cannot raise this cell
        poly = {a, b, d};
        clip(poly, scratch, 0, x0, false);
        if (!poly.empty()) clip(poly, scratch, 0, x1, true);
        if (!poly.empty()) clip(poly, scratch, 1, y0, false);
        if (!poly.empty()) clip(poly, scratch, 1, y1, true);
        for (const Vec3d& p : poly) {
          const float z = static_cast<float>(p.z());
          if (!(cell_z >= z)) cell_z = z;
        }
      }
  }
}

double median_point_spacing(const std::vector<Vec3f>& points, std::size_t max_samples) {
  std::vector<Vec2d> xy;
  xy.reserve(points.size());
  Vec2d lo = Vec2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3f& p : points)
    if (p.allFinite()) {
      xy.emplace_back(p.x(), p.y());
      lo = lo.cwiseMin(xy.back());
      hi = hi.cwiseMax(xy.back());
    }
  if (xy.size() < 2) return 0.0;
  const Vec2d extent = hi - lo;
  const double area = std::max(extent.x(), 1e-9) * std::max(extent.y(), 1e-9);
  // A bucket holds a few points on average, so the 3×3 buckets around a point usually hold its
  // nearest neighbour; a point whose neighbour lies farther counts as one bucket away (a lower
  // bound, which keeps the median robust).
  const double bucket = std::max(std::sqrt(area / static_cast<double>(xy.size())) * 2.0, 1e-6);
  const long bw = static_cast<long>(extent.x() / bucket) + 1, bh = static_cast<long>(extent.y() / bucket) + 1;
  if (static_cast<double>(bw) * static_cast<double>(bh) > 4.0 * static_cast<double>(xy.size()) + 16) return 0.0;
  auto key = [&](const Vec2d& p) {
    return static_cast<long>((p.y() - lo.y()) / bucket) * bw + static_cast<long>((p.x() - lo.x()) / bucket);
  };
  std::vector<std::uint32_t> order(xy.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
  std::vector<long> keys(xy.size());
  for (std::size_t k = 0; k < xy.size(); ++k) keys[k] = key(xy[k]);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  std::vector<std::size_t> start(static_cast<std::size_t>(bw * bh) + 1, 0);
  for (std::size_t k = 0; k < xy.size(); ++k) ++start[static_cast<std::size_t>(keys[k]) + 1];
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];

  const std::size_t step = std::max<std::size_t>(1, xy.size() / max_samples);
  std::vector<double> nearest;
  for (std::size_t k = 0; k < xy.size(); k += step) {
    const Vec2d& p = xy[k];
    const long bx = static_cast<long>((p.x() - lo.x()) / bucket), by = static_cast<long>((p.y() - lo.y()) / bucket);
    double best = bucket;
    for (long y = std::max(0L, by - 1); y <= std::min(bh - 1, by + 1); ++y)
      for (long x = std::max(0L, bx - 1); x <= std::min(bw - 1, bx + 1); ++x) {
        const std::size_t b = static_cast<std::size_t>(y * bw + x);
        for (std::size_t m = start[b]; m < start[b + 1]; ++m) {
          const double d = (xy[order[m]] - p).norm();
          if (d > 1e-9) best = std::min(best, d);
        }
      }
    nearest.push_back(best);
  }
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

}  // namespace reconplan::proxy
