#include "reconplan/airspace/min_distance_airspace.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "reconplan/util/error.h"

namespace reconplan {

void MinDistanceAirspaceOptions::check() const {
  airspace_limits_schema().check(*this, "airspace");
  if (!std::isfinite(ground_cell_m) || ground_cell_m <= 0.0) throw ConfigError("airspace: ground_cell_m must be > 0");
}

void add_min_distance_airspace_parameters(ParameterSchema& schema) {
  for (const ParamSpec& spec : airspace_limits_schema().schema().specs()) schema.append(spec);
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
  airspace_limits_schema().read_into(params, o);
  return o;
}

MinDistanceAirspace::MinDistanceAirspace(const TriangleMesh& obstacles, const MinDistanceAirspaceOptions& options,
                                         GroundGrid ground)
    : options_(options) {
  options_.check();
  if (obstacles.empty()) throw InputError("airspace: the obstacle mesh has no triangles");
  bvh_ = std::make_unique<TriangleBvh>(obstacles);
  triangle_normals_.resize(obstacles.num_triangles());
  for (std::size_t t = 0; t < obstacles.num_triangles(); ++t) triangle_normals_[t] = triangle_normal(obstacles, t);
  const Box3f box = bounding_box(obstacles);
  const double m = options_.bounds_margin_m;
  const Vec2d lo(box.min().x() - m, box.min().y() - m), hi(box.max().x() + m, box.max().y() + m);
  if (ground.empty()) {
    ground_ = ground_by_opening(top_surface_grid(obstacles), options_.ground_window_m);
  } else {
    for (float h : ground.heights)
      if (!std::isfinite(h)) throw InputError("airspace: the ground model has a non-finite height");
    ground_ = std::move(ground);
  }
  slopes_ = ground_slopes(ground_);
  const auto [gmin, gmax] = ground_.range();
  bounds_ = Box3d(Vec3d(lo.x(), lo.y(), gmin + options_.floor_above_ground_m),
                  Vec3d(hi.x(), hi.y(), gmax + options_.ceiling_above_ground_m));
}

GroundGrid MinDistanceAirspace::top_surface_grid(const TriangleMesh& obstacles) const {
  const Box3f box = bounding_box(obstacles);
  const double m = options_.bounds_margin_m;
  const Vec2d lo(box.min().x() - m, box.min().y() - m), hi(box.max().x() + m, box.max().y() + m);
  GroundGrid grid;
  // At most 1024 nodes per side: the ground is smooth at that scale (buildings are removed).
  grid.spacing = std::max(options_.ground_cell_m, std::max(hi.x() - lo.x(), hi.y() - lo.y()) / 1023.0);
  grid.origin = lo;
  grid.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / grid.spacing)) + 1;
  grid.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / grid.spacing)) + 1;
  grid.heights.assign(static_cast<std::size_t>(grid.nx) * grid.ny, std::numeric_limits<float>::quiet_NaN());
  const double top = box.max().z() + 1.0;
  tbb::parallel_for(0, grid.ny, [&](int j) {
    for (int i = 0; i < grid.nx; ++i) {
      // Nodes in the margin look at the border of the obstacles: the terrain continues there.
      const Vec3d from(std::clamp(lo.x() + i * grid.spacing, double(box.min().x()), double(box.max().x())),
                       std::clamp(lo.y() + j * grid.spacing, double(box.min().y()), double(box.max().y())), top);
      if (const auto hit = bvh_->intersect(from, Vec3d(0.0, 0.0, -1.0)))
        grid.at(i, j) = static_cast<float>(top - hit->t);
    }
  });
  // Nodes over nothing (gaps in a mesh without ground) take the lowest surface: the floor there is
  // the scene's lowest ground, the surface distance still applies.
  for (float& h : grid.heights)
    if (!std::isfinite(h)) h = box.min().z();
  grid.source = "top surface of the obstacles";
  return grid;
}

double MinDistanceAirspace::ground_height(const Vec2d& xy) const { return ground_.height_at(xy); }

double MinDistanceAirspace::ground_distance(const Vec2d& xy, double gap) const {
  if (gap <= 0.0) return gap;
  const double global = gap / std::sqrt(1.0 + slopes_.global * slopes_.global);
  // A ball of radius ≤ spacing around a point of cell (i, j) stays inside the cell's 3×3 block,
  // whose steepest slope bounds the ground's there (outside the grid the ground is the clamped
  // border, no steeper).
  const int cx = std::max(ground_.nx - 1, 1), cy = std::max(ground_.ny - 1, 1);
  const int i = std::clamp(static_cast<int>(std::floor((xy.x() - ground_.origin.x()) / ground_.spacing)), 0, cx - 1);
  const int j = std::clamp(static_cast<int>(std::floor((xy.y() - ground_.origin.y()) / ground_.spacing)), 0, cy - 1);
  const double local_slope = slopes_.neighbourhood[static_cast<std::size_t>(j) * cx + i];
  const double local = std::min(ground_.spacing, gap / std::sqrt(1.0 + local_slope * local_slope));
  return std::max(global, local);
}

double MinDistanceAirspace::plane_clearance(const Vec3d& p) const {
  const Vec2d xy = p.head<2>();
  const double g = ground_height(xy);
  double c = std::min({p.x() - bounds_.min().x(), bounds_.max().x() - p.x(), p.y() - bounds_.min().y(),
                       bounds_.max().y() - p.y()});
  c = std::min(c, ground_distance(xy, p.z() - (g + options_.floor_above_ground_m)));
  c = std::min(c, ground_distance(xy, g + options_.ceiling_above_ground_m - p.z()));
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
    << options_.floor_above_ground_m << "-" << options_.ceiling_above_ground_m << " m above the ground below ("
    << ground_.source << "), margin " << options_.bounds_margin_m << " m";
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
          {"ground", {{"source", ground_.source}, {"nodes", {ground_.nx, ground_.ny}}, {"spacing_m", ground_.spacing},
                      {"min", ground_.range().first}, {"max", ground_.range().second},
                      {"steepest_slope", slopes_.global}}},
          {"obstacle_triangles", bvh_->num_triangles()}};
}

}  // namespace reconplan
