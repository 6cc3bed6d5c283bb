// Queries on the binned-SAH tree of geometry/sah_bvh.h. Boxes are float (padded outwards by a few
// ulps so that double-precision queries never miss a triangle that touches a box face); all
// queries run in double.
#include "reconplan/geometry/triangle_bvh.h"

#include <utility>

#include <algorithm>
#include <array>
#include <cmath>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

constexpr int kStackSize = 128;  // > the builder's depth bound (sah_bvh.h)

double box_distance2(const Box3f& box, const Vec3d& p) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = box.min()[k], hi = box.max()[k];
    const double d = p[k] < lo ? lo - p[k] : (p[k] > hi ? p[k] - hi : 0.0);
    d2 += d * d;
  }
  return d2;
}

Vec3d closest_on_segment(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
  const Vec3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

/// Exact closest point of p on triangle abc by Voronoi regions (Ericson, Real-Time Collision
/// Detection, §5.1.5); degenerate triangles fall back to their edges.
Vec3d closest_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double scale2 = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
  if (!(ab.cross(ac).squaredNorm() > 1e-24 * scale2 * scale2)) {
    const Vec3d candidates[3] = {closest_on_segment(p, a, b), closest_on_segment(p, b, c),
                                 closest_on_segment(p, c, a)};
    return *std::min_element(std::begin(candidates), std::end(candidates),
                             [&](const Vec3d& x, const Vec3d& y) {
                               return (x - p).squaredNorm() < (y - p).squaredNorm();
                             });
  }
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct Ray {
  Vec3d origin, direction, inv_direction;
  explicit Ray(const Vec3d& o, const Vec3d& d) : origin(o), direction(d) {
    for (int k = 0; k < 3; ++k) inv_direction[k] = 1.0 / d[k];  // ±inf for zero components
  }
};

/// Parametric overlap of the ray with the box, clipped to [t_min, t_max]; false if empty.
bool ray_box(const Ray& ray, const Box3f& box, double t_min, double t_max, double& t_entry) {
  for (int k = 0; k < 3; ++k) {
    const double lo = box.min()[k], hi = box.max()[k];
    if (ray.direction[k] == 0.0) {
      if (ray.origin[k] < lo || ray.origin[k] > hi) return false;
      continue;
    }
    double t0 = (lo - ray.origin[k]) * ray.inv_direction[k];
    double t1 = (hi - ray.origin[k]) * ray.inv_direction[k];
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_min > t_max) return false;
  }
  t_entry = t_min;
  return true;
}

struct TriangleHit {
  double t, u, v;
};

/// Möller–Trumbore in double precision with edge tests widened by a tiny barycentric tolerance, so
/// that rounding cannot open a crack along an edge or vertex shared by adjacent triangles (a ray
/// through it may report either of them).
constexpr double kBarycentricTolerance = 1e-10;
std::optional<TriangleHit> ray_triangle(const Ray& ray, const Vec3d& a, const Vec3d& b,
                                        const Vec3d& c, double t_min, double t_max) {
  const Vec3d e1 = b - a, e2 = c - a;
  const Vec3d pvec = ray.direction.cross(e2);
  const double det = e1.dot(pvec);
  if (det == 0.0 || !std::isfinite(det)) return std::nullopt;
  const double inv_det = 1.0 / det;
  const Vec3d tvec = ray.origin - a;
  const double u = tvec.dot(pvec) * inv_det;
  if (u < -kBarycentricTolerance || u > 1.0 + kBarycentricTolerance) return std::nullopt;
  const Vec3d qvec = tvec.cross(e1);
  const double v = ray.direction.dot(qvec) * inv_det;
  if (v < -kBarycentricTolerance || u + v > 1.0 + kBarycentricTolerance) return std::nullopt;
  const double t = e2.dot(qvec) * inv_det;
  if (t < t_min || t > t_max) return std::nullopt;
  return TriangleHit{t, u, v};
}

double orient2d(const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

bool on_segment_2d(const Vec2d& a, const Vec2d& b, const Vec2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool segments_touch_2d(const Vec2d& p1, const Vec2d& p2, const Vec2d& q1, const Vec2d& q2) {
  const double d1 = orient2d(q1, q2, p1), d2 = orient2d(q1, q2, p2);
  const double d3 = orient2d(p1, p2, q1), d4 = orient2d(p1, p2, q2);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  return (d1 == 0 && on_segment_2d(q1, q2, p1)) || (d2 == 0 && on_segment_2d(q1, q2, p2)) ||
         (d3 == 0 && on_segment_2d(p1, p2, q1)) || (d4 == 0 && on_segment_2d(p1, p2, q2));
}

bool inside_triangle_2d(const Vec2d& p, const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  const double d1 = orient2d(a, b, p), d2 = orient2d(b, c, p), d3 = orient2d(c, a, p);
  const bool has_negative = d1 < 0 || d2 < 0 || d3 < 0;
  const bool has_positive = d1 > 0 || d2 > 0 || d3 > 0;
  return !(has_negative && has_positive);
}

/// The segment p-q against triangle abc when the segment lies (numerically) in the triangle's
/// plane, where Möller–Trumbore cannot decide: a 2D test in the plane's dominant projection.
bool coplanar_segment_touches(const Vec3d& p, const Vec3d& q, const Vec3d& a, const Vec3d& b,
                              const Vec3d& c, const Vec3d& normal) {
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int i = (drop + 1) % 3, j = (drop + 2) % 3;
  const auto project = [&](const Vec3d& x) { return Vec2d(x[i], x[j]); };
  const Vec2d p2 = project(p), q2 = project(q), a2 = project(a), b2 = project(b), c2 = project(c);
  return inside_triangle_2d(p2, a2, b2, c2) || inside_triangle_2d(q2, a2, b2, c2) ||
         segments_touch_2d(p2, q2, a2, b2) || segments_touch_2d(p2, q2, b2, c2) ||
         segments_touch_2d(p2, q2, c2, a2);
}

bool segment_touches_triangle(const Ray& ray, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d normal = (b - a).cross(c - a);
  const double normal_norm = normal.norm();
  const double direction_norm = ray.direction.norm();
  if (std::abs(normal.dot(ray.direction)) <= 1e-12 * normal_norm * direction_norm) {
    // Parallel to the plane: only a segment lying in the plane can touch the triangle.
    const double scale = std::max({(b - a).norm(), (c - a).norm(), direction_norm});
    const double plane_distance = std::abs(normal.dot(ray.origin - a)) / normal_norm;
    if (!(plane_distance <= 1e-9 * scale)) return false;
    return coplanar_segment_touches(ray.origin, ray.origin + ray.direction, a, b, c, normal);
  }
  return ray_triangle(ray, a, b, c, 0.0, 1.0).has_value();
}

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) : vertices_(mesh.vertices) {
  const auto num_vertices = static_cast<long long>(vertices_.size());
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    if (!vertices_[i].allFinite()) {
      throw InputError("TriangleBvh: vertex " + std::to_string(i) +
                       " has a non-finite coordinate; validate the mesh first");
    }
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Vec3i& t = mesh.triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= num_vertices) {
      throw InputError("TriangleBvh: triangle " + std::to_string(i) +
                       " has a vertex index out of range (the mesh has " +
                       std::to_string(num_vertices) + " vertices)");
    }
  }
  SahBvhTree tree = build_sah_bvh(mesh);
  nodes_ = std::move(tree.nodes);
  const auto n = static_cast<std::uint32_t>(tree.order.size());

  // Pad boxes outwards so that rounding in the double-precision slab test cannot cull a triangle
  // lying exactly on a box face.
  const float inf = std::numeric_limits<float>::infinity();
  for (Node& node : nodes_) {
    for (int k = 0; k < 3; ++k) {
      node.box.min()[k] = std::nextafter(std::nextafter(node.box.min()[k], -inf), -inf);
      node.box.max()[k] = std::nextafter(std::nextafter(node.box.max()[k], inf), inf);
    }
  }
  triangles_.resize(n);
  ids_ = std::move(tree.order);
  for (std::uint32_t i = 0; i < n; ++i) triangles_[i] = mesh.triangles[ids_[i]];
}

TriangleBvh::ClosestPoint TriangleBvh::closest_point(const Vec3d& p, double max_distance) const {
  ClosestPoint best;
  if (nodes_.empty() || !(max_distance >= 0.0)) return best;
  double best2 = max_distance * max_distance;
  bool found = false;
  std::array<std::uint32_t, kStackSize> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_distance2(node.box, p) > best2) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Vec3i& t = triangles_[i];
        const Vec3d q = closest_on_triangle(p, vertices_[t[0]].cast<double>(),
                                            vertices_[t[1]].cast<double>(),
                                            vertices_[t[2]].cast<double>());
        const double d2 = (q - p).squaredNorm();
        if (d2 < best2 || (!found && d2 <= best2)) {
          best2 = d2;
          found = true;
          best.point = q;
          best.triangle = ids_[i];
        }
      }
      continue;
    }
    const auto self = static_cast<std::uint32_t>(&node - nodes_.data());
    std::uint32_t near_child = self + 1, far_child = node.first;
    double near_d2 = box_distance2(nodes_[near_child].box, p);
    double far_d2 = box_distance2(nodes_[far_child].box, p);
    if (far_d2 < near_d2) {
      std::swap(near_child, far_child);
      std::swap(near_d2, far_d2);
    }
    if (far_d2 <= best2) stack[top++] = far_child;
    if (near_d2 <= best2) stack[top++] = near_child;
  }
  if (found) best.distance = std::sqrt(best2);
  return best;
}

std::optional<TriangleBvh::RayHit> TriangleBvh::intersect(const Vec3d& origin,
                                                          const Vec3d& direction, double t_min,
                                                          double t_max) const {
  if (nodes_.empty() || !(t_min <= t_max)) return std::nullopt;
  const Ray ray(origin, direction);
  std::optional<RayHit> best;
  std::array<std::uint32_t, kStackSize> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t index = stack[--top];
    const Node& node = nodes_[index];
    double entry = 0.0;
    if (!ray_box(ray, node.box, t_min, t_max, entry)) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Vec3i& t = triangles_[i];
        const auto hit =
            ray_triangle(ray, vertices_[t[0]].cast<double>(), vertices_[t[1]].cast<double>(),
                         vertices_[t[2]].cast<double>(), t_min, t_max);
        if (hit) {
          t_max = hit->t;  // only closer hits from now on
          best = RayHit{hit->t, ids_[i], hit->u, hit->v};
        }
      }
      continue;
    }
    std::uint32_t near_child = index + 1, far_child = node.first;
    double near_entry = 0.0, far_entry = 0.0;
    const bool near_hit = ray_box(ray, nodes_[near_child].box, t_min, t_max, near_entry);
    const bool far_hit = ray_box(ray, nodes_[far_child].box, t_min, t_max, far_entry);
    if (near_hit && far_hit && far_entry < near_entry) std::swap(near_child, far_child);
    if (near_hit && far_hit) {
      stack[top++] = far_child;
      stack[top++] = near_child;
    } else if (near_hit) {
      stack[top++] = near_child;
    } else if (far_hit) {
      stack[top++] = far_child;
    }
  }
  return best;
}

bool TriangleBvh::segment_intersects(const Vec3d& a, const Vec3d& b) const {
  if (nodes_.empty()) return false;
  const Ray ray(a, b - a);
  std::array<std::uint32_t, kStackSize> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t index = stack[--top];
    const Node& node = nodes_[index];
    double entry = 0.0;
    if (!ray_box(ray, node.box, 0.0, 1.0, entry)) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Vec3i& t = triangles_[i];
        if (segment_touches_triangle(ray, vertices_[t[0]].cast<double>(),
                                     vertices_[t[1]].cast<double>(),
                                     vertices_[t[2]].cast<double>())) {
          return true;
        }
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = index + 1;
  }
  return false;
}

}  // namespace reconplan
