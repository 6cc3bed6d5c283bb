#include "reconplan/scene/polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan::scene {
namespace {

struct Node {
  Vec2d p;
  int id;
};

double cross(const Vec2d& a, const Vec2d& b) { return a.x() * b.y() - a.y() * b.x(); }
double orient(const Vec2d& a, const Vec2d& b, const Vec2d& c) { return cross(b - a, c - b); }

/// Tolerances relative to the size of the polygon.
struct Tolerance {
  double length;  ///< two points closer than this are the same point
  double area;    ///< |cross| below this is collinear
};

bool same_point(const Vec2d& a, const Vec2d& b, const Tolerance& tol) {
  return (a - b).squaredNorm() <= tol.length * tol.length;
}

/// Direction w leaves vertex v into the polygon, whose interior lies left of prev→v and v→next.
bool in_cone(const Vec2d& prev, const Vec2d& v, const Vec2d& next, const Vec2d& w, const Tolerance& tol) {
  const double turn = orient(prev, v, next);
  const double left_of_in = cross(v - prev, w);
  const double left_of_out = cross(next - v, w);
  if (turn > tol.area) return left_of_in > tol.area && left_of_out > tol.area;  // convex corner
  return left_of_in > tol.area || left_of_out > tol.area;                      // reflex or straight
}

bool on_segment(const Vec2d& a, const Vec2d& b, const Vec2d& p, const Tolerance& tol) {
  if (std::abs(orient(a, b, p)) > tol.area) return false;
  const Vec2d ab = b - a;
  const double t = (p - a).dot(ab);
  return t >= -tol.length * ab.norm() && t <= ab.squaredNorm() + tol.length * ab.norm();
}

/// Segment a-b (a new bridge) conflicts with edge c-d: they cross, touch, or overlap anywhere
/// other than at one shared endpoint.
bool conflicts(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d, const Tolerance& tol) {
  const bool ca = same_point(c, a, tol), cb = same_point(c, b, tol);
  const bool da = same_point(d, a, tol), db = same_point(d, b, tol);
  if ((ca || cb) && (da || db)) return true;  // the same segment again
  if (ca || cb || da || db) {
    const Vec2d& shared = (ca || cb) ? c : d;
    const Vec2d& edge_other = (ca || cb) ? d : c;
    const Vec2d& seg_other = (ca || da) ? b : a;
    const Vec2d u = edge_other - shared, w = seg_other - shared;
    return std::abs(cross(u, w)) <= tol.area && u.dot(w) > 0.0;  // collinear overlap
  }
  const double o1 = orient(a, b, c), o2 = orient(a, b, d);
  const double o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > tol.area && o2 < -tol.area) || (o1 < -tol.area && o2 > tol.area)) &&
      ((o3 > tol.area && o4 < -tol.area) || (o3 < -tol.area && o4 > tol.area)))
    return true;
  return on_segment(a, b, c, tol) || on_segment(a, b, d, tol) || on_segment(c, d, a, tol) ||
         on_segment(c, d, b, tol);
}

bool ring_conflicts(const std::vector<Node>& ring, const Vec2d& a, const Vec2d& b, const Tolerance& tol) {
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (conflicts(a, b, ring[i].p, ring[(i + 1) % ring.size()].p, tol)) return true;
  return false;
}

std::vector<Node> make_ring(const std::vector<Vec2d>& points, int first_id, bool want_ccw) {
  std::vector<Node> ring;
  for (std::size_t i = 0; i < points.size(); ++i) ring.push_back({points[i], first_id + static_cast<int>(i)});
  if ((signed_area(points) > 0.0) != want_ccw) std::reverse(ring.begin(), ring.end());
  return ring;
}

/// Joins `hole` into `ring` by a bridge from the hole's right-most vertex to the nearest ring
/// vertex that sees it, giving one weakly simple ring (the bridge's two ends appear twice).
void merge_hole(std::vector<Node>& ring, const std::vector<Node>& hole,
                const std::vector<std::vector<Node>>& other_holes, const Tolerance& tol) {
  std::size_t m = 0;
  for (std::size_t i = 1; i < hole.size(); ++i)
    if (hole[i].p.x() > hole[m].p.x() || (hole[i].p.x() == hole[m].p.x() && hole[i].p.y() > hole[m].p.y())) m = i;
  const Vec2d& mp = hole[m].p;
  const Vec2d& m_prev = hole[(m + hole.size() - 1) % hole.size()].p;
  const Vec2d& m_next = hole[(m + 1) % hole.size()].p;

  std::vector<std::size_t> order(ring.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return (ring[i].p - mp).squaredNorm() < (ring[j].p - mp).squaredNorm();
  });
  for (std::size_t k : order) {
    const Vec2d& pp = ring[k].p;
    if (same_point(pp, mp, tol)) continue;
    if (!in_cone(ring[(k + ring.size() - 1) % ring.size()].p, pp, ring[(k + 1) % ring.size()].p, mp - pp, tol)) continue;
    if (!in_cone(m_prev, mp, m_next, pp - mp, tol)) continue;
    if (ring_conflicts(ring, pp, mp, tol) || ring_conflicts(hole, pp, mp, tol)) continue;
    bool blocked = false;
    for (const auto& other : other_holes) blocked = blocked || ring_conflicts(other, pp, mp, tol);
    if (blocked) continue;
    std::vector<Node> merged(ring.begin(), ring.begin() + static_cast<long>(k) + 1);
    for (std::size_t i = 0; i <= hole.size(); ++i) merged.push_back(hole[(m + i) % hole.size()]);
    merged.push_back(ring[k]);
    merged.insert(merged.end(), ring.begin() + static_cast<long>(k) + 1, ring.end());
    ring = std::move(merged);
    return;
  }
  throw Error("polygon triangulation: a hole cannot be connected to the outer ring (hole outside, "
              "touching or overlapping another ring)");
}

}  // namespace

double signed_area(const std::vector<Vec2d>& ring) {
  double twice = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) twice += cross(ring[i], ring[(i + 1) % ring.size()]);
  return 0.5 * twice;
}

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec2d>& outer,
                                                    const std::vector<std::vector<Vec2d>>& holes) {
  if (outer.size() < 3) throw Error("polygon triangulation: the outer ring has fewer than 3 vertices");
  Box3d box;  // only x, y used
  for (const auto& p : outer) box.extend(Vec3d(p.x(), p.y(), 0.0));
  const double size = std::max(box.sizes().maxCoeff(), 1e-9);
  const Tolerance tol{1e-9 * size, 1e-10 * size * size};

  std::vector<Node> ring = make_ring(outer, 0, true);
  std::vector<std::vector<Node>> hole_rings;
  int next_id = static_cast<int>(outer.size());
  for (const auto& h : holes) {
    if (h.size() < 3) throw Error("polygon triangulation: a hole has fewer than 3 vertices");
    hole_rings.push_back(make_ring(h, next_id, false));
    next_id += static_cast<int>(h.size());
  }
  // Right-most holes first, so each bridge runs towards the outside without crossing later holes.
  auto max_x = [](const std::vector<Node>& r) {
    double x = -INFINITY;
    for (const auto& n : r) x = std::max(x, n.p.x());
    return x;
  };
  std::sort(hole_rings.begin(), hole_rings.end(),
            [&](const auto& a, const auto& b) { return max_x(a) > max_x(b); });
  for (std::size_t h = 0; h < hole_rings.size(); ++h) {
    const std::vector<std::vector<Node>> rest(hole_rings.begin() + static_cast<long>(h) + 1, hole_rings.end());
    merge_hole(ring, hole_rings[h], rest, tol);
  }

  // Ear clipping over a doubly linked ring.
  const std::size_t n = ring.size();
  std::vector<std::size_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  auto is_ear = [&](std::size_t b) {
    const std::size_t a = prev[b], c = next[b];
    const Vec2d &pa = ring[a].p, &pb = ring[b].p, &pc = ring[c].p;
    if (orient(pa, pb, pc) <= tol.area) return false;
    if (!in_cone(ring[prev[a]].p, pa, pb, pc - pa, tol) && !same_point(ring[prev[a]].p, pc, tol)) return false;
    if (!in_cone(pb, pc, ring[next[c]].p, pa - pc, tol) && !same_point(ring[next[c]].p, pa, tol)) return false;
    for (std::size_t v = next[c]; v != a; v = next[v]) {
      const Vec2d& pv = ring[v].p;
      if (same_point(pv, pa, tol) || same_point(pv, pb, tol) || same_point(pv, pc, tol)) continue;
      if (orient(pa, pb, pv) >= -tol.area && orient(pb, pc, pv) >= -tol.area && orient(pc, pa, pv) >= -tol.area)
        return false;
    }
    return true;
  };

  std::vector<std::array<int, 3>> triangles;
  triangles.reserve(n);
  std::size_t remaining = n, current = 0;
  while (remaining > 3) {
    std::size_t tried = 0, b = current;
    while (tried < remaining && !is_ear(b)) {
      b = next[b];
      ++tried;
    }
    if (tried == remaining)
      throw Error("polygon triangulation failed: no ear among " + std::to_string(remaining) +
                  " remaining vertices (self-intersecting or degenerate polygon)");
    triangles.push_back({ring[prev[b]].id, ring[b].id, ring[next[b]].id});
    next[prev[b]] = next[b];
    prev[next[b]] = prev[b];
    current = prev[b];
    --remaining;
  }
  const std::size_t b = current;
  if (orient(ring[prev[b]].p, ring[b].p, ring[next[b]].p) > tol.area)
    triangles.push_back({ring[prev[b]].id, ring[b].id, ring[next[b]].id});
  return triangles;
}

}  // namespace reconplan::scene
