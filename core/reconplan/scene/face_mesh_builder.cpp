#include "reconplan/scene/face_mesh_builder.h"

#include <cmath>

#include <fmt/format.h>

#include "reconplan/scene/polygon_triangulation.h"
#include "reconplan/util/error.h"

namespace reconplan {

const char* surface_kind_name(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::Ground: return "ground";
    case SurfaceKind::GroundBase: return "ground_base";
    case SurfaceKind::Wall: return "wall";
    case SurfaceKind::Roof: return "roof";
    case SurfaceKind::Overhang: return "overhang";
  }
  return "unknown";
}

namespace scene {
namespace {

constexpr double kWeldGrid = 1e-3;  // m; the generator keeps distinct vertices ≥ 5 cm apart

/// Drops repeated consecutive points (a hip roof over a square footprint has a ridge of length 0).
std::vector<Vec3d> without_repeats(const std::vector<Vec3d>& ring) {
  std::vector<Vec3d> out;
  for (const auto& p : ring)
    if (out.empty() || (p - out.back()).norm() > kWeldGrid) out.push_back(p);
  while (out.size() > 1 && (out.front() - out.back()).norm() <= kWeldGrid) out.pop_back();
  return out;
}

}  // namespace

Vec3d newell_normal(const std::vector<Vec3d>& ring) {
  Vec3d n = Vec3d::Zero();
  for (std::size_t i = 0; i < ring.size(); ++i) n += ring[i].cross(ring[(i + 1) % ring.size()]);
  return n;
}

std::uint32_t FaceMeshBuilder::vertex(const Vec3d& p) {
  const Eigen::Matrix<std::int64_t, 3, 1> key(std::llround(p.x() / kWeldGrid), std::llround(p.y() / kWeldGrid),
                                              std::llround(p.z() / kWeldGrid));
  auto [it, inserted] = index_.try_emplace(key, static_cast<std::uint32_t>(mesh_.vertices.size()));
  if (inserted) mesh_.vertices.push_back(p.cast<float>());
  return it->second;
}

void FaceMeshBuilder::add(const PlanarFace& face) {
  const std::vector<Vec3d> outer = without_repeats(face.outer);
  std::vector<std::vector<Vec3d>> holes;
  for (const auto& h : face.holes) holes.push_back(without_repeats(h));
  Vec3d n = newell_normal(outer);
  if (outer.size() < 3 || n.norm() < 1e-9) throw Error("scene generator: degenerate face (zero area)");
  n.normalize();
  if (n.dot(face.outward) < 0.0) n = -n;

  // Right-handed frame (u, v, n): counter-clockwise in (u, v) is counter-clockwise seen from outside.
  const Vec3d axis = std::abs(n.x()) < 0.9 ? Vec3d::UnitX() : Vec3d::UnitY();
  const Vec3d u = axis.cross(n).normalized();
  const Vec3d v = n.cross(u);
  std::vector<Vec3d> points = outer;
  auto project = [&](const std::vector<Vec3d>& ring) {
    std::vector<Vec2d> flat;
    for (const auto& p : ring) flat.emplace_back(p.dot(u), p.dot(v));
    return flat;
  };
  const std::vector<Vec2d> outer2 = project(outer);
  std::vector<std::vector<Vec2d>> holes2;
  for (const auto& h : holes) {
    holes2.push_back(project(h));
    points.insert(points.end(), h.begin(), h.end());
  }
  std::vector<std::array<int, 3>> triangles;
  try {
    triangles = triangulate_polygon(outer2, holes2);
  } catch (const Error& e) {
    std::string where;
    for (const auto& p : outer) where += fmt::format(" ({:.3f},{:.3f},{:.3f})", p.x(), p.y(), p.z());
    for (const auto& h : holes) {
      where += " hole";
      for (const auto& p : h) where += fmt::format(" ({:.3f},{:.3f},{:.3f})", p.x(), p.y(), p.z());
    }
    throw Error(fmt::format("scene generator: {} face of part {}:{}: {}", surface_kind_name(face.kind), face.part,
                            where, e.what()));
  }
  for (const auto& t : triangles) {
    const Vec3i tri(static_cast<int>(vertex(points[static_cast<std::size_t>(t[0])])),
                    static_cast<int>(vertex(points[static_cast<std::size_t>(t[1])])),
                    static_cast<int>(vertex(points[static_cast<std::size_t>(t[2])])));
    mesh_.triangles.push_back(tri);
    kinds_.push_back(face.kind);
    parts_.push_back(face.part);
  }
}

}  // namespace scene
}  // namespace reconplan
