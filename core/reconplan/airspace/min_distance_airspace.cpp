#include "reconplan/airspace/min_distance_airspace.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reconplan/util/error.h"

namespace reconplan {

namespace {

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

void MinDistanceAirspaceOptions::check() const {
  auto fail = [](const std::string& field, const std::string& why) {
    throw ConfigError("airspace: " + field + " " + why);
  };
  if (!finite_nonneg(min_distance_m)) fail("min_distance_m", "must be a finite value >= 0");
  if (!finite_nonneg(floor_above_ground_m)) fail("floor_above_ground_m", "must be a finite value >= 0");
  if (!std::isfinite(ceiling_above_ground_m) || ceiling_above_ground_m <= floor_above_ground_m) {
    fail("ceiling_above_ground_m", "must be finite and above floor_above_ground_m (" +
                                       std::to_string(floor_above_ground_m) + " m)");
  }
  if (!finite_nonneg(bounds_margin_m)) fail("bounds_margin_m", "must be a finite value >= 0");
  if (!std::isfinite(ground_cell_m) || ground_cell_m <= 0.0) fail("ground_cell_m", "must be > 0");
}

void add_min_distance_airspace_parameters(ParameterSchema& schema) {
  schema.real("min_distance_m", 2.5).range(0.0, 1000.0).with_unit("m")
      .describe("minimum distance to any surface of the proxy");
  schema.real("ceiling_above_ground_m", 120.0).range(0.0, 10000.0).with_unit("m")
      .describe("highest flight altitude above the ground below");
  schema.real("floor_above_ground_m", 2.5).range(0.0, 10000.0).with_unit("m")
      .describe("lowest flight altitude above the ground below");
  schema.real("bounds_margin_m", 10.0).range(0.0, 100000.0).with_unit("m")
      .describe("how far the airspace extends beyond the scene's footprint");
}

ParameterSchema airspace_schema() {
  ParameterSchema schema;
  schema.text("model", "min_distance").one_of({"min_distance", "height_map"})
      .describe("airspace model: min_distance (distance to the proxy) or height_map (dilated height map, §4.1)");
  add_min_distance_airspace_parameters(schema);
  return schema;
}

MinDistanceAirspaceOptions min_distance_airspace_options(const ParameterSet& params) {
  MinDistanceAirspaceOptions o;
  o.min_distance_m = params.get_real("min_distance_m");
  o.ceiling_above_ground_m = params.get_real("ceiling_above_ground_m");
  o.floor_above_ground_m = params.get_real("floor_above_ground_m");
  o.bounds_margin_m = params.get_real("bounds_margin_m");
  if (o.ceiling_above_ground_m <= o.floor_above_ground_m) {
    params.fail("ceiling_above_ground_m",
                "ceiling_above_ground_m (" + std::to_string(o.ceiling_above_ground_m) +
                    ") must be above floor_above_ground_m (" + std::to_string(o.floor_above_ground_m) + ")");
  }
  return o;
}

MinDistanceAirspace::MinDistanceAirspace(const TriangleMesh& proxy, const MinDistanceAirspaceOptions& options)
    : options_(options) {
  options_.check();
  if (proxy.empty()) throw InputError("airspace: the proxy mesh has no triangles");
  bvh_ = std::make_unique<TriangleBvh>(proxy);
  triangle_normals_.resize(proxy.num_triangles());
  for (std::size_t t = 0; t < proxy.num_triangles(); ++t) triangle_normals_[t] = triangle_normal(proxy, t);
  build_ground_grid(proxy);
}

void MinDistanceAirspace::build_ground_grid(const TriangleMesh& proxy) {
  const Box3f box = bounding_box(proxy);
  const double m = options_.bounds_margin_m;
  const Vec2d lo(box.min().x() - m, box.min().y() - m);
  const Vec2d hi(box.max().x() + m, box.max().y() + m);
  grid_cell_ = options_.ground_cell_m;
  // Keep the grid small for huge scenes: at most ~512 nodes per side.
  grid_cell_ = std::max(grid_cell_, std::max(hi.x() - lo.x(), hi.y() - lo.y()) / 511.0);
  grid_origin_ = lo;
  grid_nx_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / grid_cell_)) + 1;
  grid_ny_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / grid_cell_)) + 1;
  const double inf = std::numeric_limits<double>::infinity();
  ground_.assign(static_cast<std::size_t>(grid_nx_) * grid_ny_, inf);

  // A node's ground is the lowest vertex of any triangle whose footprint comes within one cell of
  // it. Buildings stand on the ground, so the lowest surface is the ground (a lower estimate on
  // sloped terrain with large triangles, which only makes the floor more permissive; the surface
  // distance still applies everywhere).
  for (const Vec3i& tri : proxy.triangles) {
    const Vec3f& a = proxy.vertices[tri[0]];
    const Vec3f& b = proxy.vertices[tri[1]];
    const Vec3f& c = proxy.vertices[tri[2]];
    const double zmin = std::min({a.z(), b.z(), c.z()});
    const double xmin = std::min({a.x(), b.x(), c.x()}) - grid_cell_, xmax = std::max({a.x(), b.x(), c.x()}) + grid_cell_;
    const double ymin = std::min({a.y(), b.y(), c.y()}) - grid_cell_, ymax = std::max({a.y(), b.y(), c.y()}) + grid_cell_;
    const int i0 = std::max(0, static_cast<int>(std::ceil((xmin - lo.x()) / grid_cell_)));
    const int i1 = std::min(grid_nx_ - 1, static_cast<int>(std::floor((xmax - lo.x()) / grid_cell_)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((ymin - lo.y()) / grid_cell_)));
    const int j1 = std::min(grid_ny_ - 1, static_cast<int>(std::floor((ymax - lo.y()) / grid_cell_)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        double& g = ground_[static_cast<std::size_t>(j) * grid_nx_ + i];
        g = std::min(g, zmin);
      }
    }
  }
  const double fallback = box.min().z();  // nodes far from any triangle (the margin)
  double gmin = inf, gmax = -inf;
  for (double& g : ground_) {
    if (!std::isfinite(g)) g = fallback;
    gmin = std::min(gmin, g);
    gmax = std::max(gmax, g);
  }
  double lx = 0.0, ly = 0.0;
  for (int j = 0; j < grid_ny_; ++j) {
    for (int i = 0; i < grid_nx_; ++i) {
      const double g = ground_[static_cast<std::size_t>(j) * grid_nx_ + i];
      if (i + 1 < grid_nx_) lx = std::max(lx, std::abs(ground_[static_cast<std::size_t>(j) * grid_nx_ + i + 1] - g) / grid_cell_);
      if (j + 1 < grid_ny_) ly = std::max(ly, std::abs(ground_[static_cast<std::size_t>(j + 1) * grid_nx_ + i] - g) / grid_cell_);
    }
  }
  slope_factor_ = 1.0 / std::sqrt(1.0 + lx * lx + ly * ly);
  bounds_ = Box3d(Vec3d(lo.x(), lo.y(), gmin + options_.floor_above_ground_m),
                  Vec3d(hi.x(), hi.y(), gmax + options_.ceiling_above_ground_m));
}

double MinDistanceAirspace::ground_height(const Vec2d& xy) const {
  const double fx = std::clamp((xy.x() - grid_origin_.x()) / grid_cell_, 0.0, static_cast<double>(grid_nx_ - 1));
  const double fy = std::clamp((xy.y() - grid_origin_.y()) / grid_cell_, 0.0, static_cast<double>(grid_ny_ - 1));
  const int i = std::min(static_cast<int>(fx), std::max(grid_nx_ - 2, 0));
  const int j = std::min(static_cast<int>(fy), std::max(grid_ny_ - 2, 0));
  const int i1 = std::min(i + 1, grid_nx_ - 1), j1 = std::min(j + 1, grid_ny_ - 1);
  const double u = fx - i, v = fy - j;
  auto at = [&](int a, int b) { return ground_[static_cast<std::size_t>(b) * grid_nx_ + a]; };
  return (1 - u) * (1 - v) * at(i, j) + u * (1 - v) * at(i1, j) + (1 - u) * v * at(i, j1) + u * v * at(i1, j1);
}

double MinDistanceAirspace::plane_clearance(const Vec3d& p) const {
  const double g = ground_height(p.head<2>());
  double c = std::min({p.x() - bounds_.min().x(), bounds_.max().x() - p.x(), p.y() - bounds_.min().y(),
                       bounds_.max().y() - p.y()});
  c = std::min(c, (p.z() - (g + options_.floor_above_ground_m)) * slope_factor_);
  c = std::min(c, (g + options_.ceiling_above_ground_m - p.z()) * slope_factor_);
  return c;
}

bool MinDistanceAirspace::is_inside_solid(const Vec3d& p) const {
  const auto hit = bvh_->intersect(p, Vec3d(0.0, 0.0, 1.0));
  if (!hit) return false;
  // Leaving a closed, outward-oriented solid upwards crosses a face whose normal points up.
  return triangle_normals_[hit->triangle].z() > 0.0f;
}

double MinDistanceAirspace::clearance(const Vec3d& p) const {
  if (!p.allFinite()) return -std::numeric_limits<double>::infinity();
  const double planes = plane_clearance(p);
  if (planes <= 0.0) return planes;
  const double md = options_.min_distance_m;
  // Only distances below planes + md can lower the minimum: cap the query there.
  const auto cp = bvh_->closest_point(p, planes + md);
  const double c = std::min(planes, cp.distance - md);
  if (c <= 0.0) return c;
  if (is_inside_solid(p)) {
    const double d = std::isfinite(cp.distance) ? cp.distance : bvh_->closest_point(p).distance;
    return -(md + (std::isfinite(d) ? d : 0.0));
  }
  return c;
}

bool MinDistanceAirspace::is_safe(const Vec3d& p) const { return clearance(p) > 0.0; }

std::string MinDistanceAirspace::description() const {
  std::ostringstream s;
  s << "min_distance: >= " << options_.min_distance_m << " m from the proxy, "
    << options_.floor_above_ground_m << "-" << options_.ceiling_above_ground_m << " m above ground, margin "
    << options_.bounds_margin_m << " m";
  return s.str();
}

nlohmann::json MinDistanceAirspace::statistics() const {
  return {{"model", "min_distance"},
          {"min_distance_m", options_.min_distance_m},
          {"floor_above_ground_m", options_.floor_above_ground_m},
          {"ceiling_above_ground_m", options_.ceiling_above_ground_m},
          {"bounds_margin_m", options_.bounds_margin_m},
          {"bounds_min", {bounds_.min().x(), bounds_.min().y(), bounds_.min().z()}},
          {"bounds_max", {bounds_.max().x(), bounds_.max().y(), bounds_.max().z()}},
          {"ground_grid", {grid_nx_, grid_ny_, grid_cell_}},
          {"proxy_triangles", bvh_->num_triangles()}};
}

}  // namespace reconplan
