#include "reconplan/proxy/height_map_airspace.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include "reconplan/airspace/ground_model.h"
#include "reconplan/proxy/height_map_filters.h"
#include "reconplan/proxy/height_map_mesher.h"
#include "reconplan/util/error.h"

namespace reconplan::proxy {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Horizontal distance from p to the rectangle [x0, x1] × [y0, y1].
double rect_distance(const Vec2d& p, double x0, double y0, double x1, double y1) {
  const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
  const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
  return std::hypot(dx, dy);
}

}  // namespace

namespace {

// The limits come from airspace_limits_schema(); these two keys are the model's own.
const OptionSchema<HeightMapAirspaceOptions>& height_map_option_schema() {
  static const OptionSchema<HeightMapAirspaceOptions> schema = [] {
    using O = HeightMapAirspaceOptions;
    OptionSchema<O> s;
    s.include(airspace_limits_schema());
    s.field("height_map_cell_m", &O::cell_size_m).range(0.0, 1000.0).with_unit("m")
        .describe("height_map model: airspace grid cell; 0 = max(proxy cell, min_distance_m / 5)");
    s.field("geofence_file", &O::geofence_file)
        .describe("height_map model: GeoJSON polygons with property kind = include/exclude, in the input's coordinates");
    return s;
  }();
  return schema;
}

}  // namespace

void HeightMapAirspaceOptions::check() const { height_map_option_schema().check(*this, "airspace (height_map)"); }

void add_height_map_airspace_parameters(ParameterSchema& schema) {
  for (const ParamSpec& spec : height_map_option_schema().schema().specs()) {
    if (!schema.find(spec.name)) schema.append(spec);
  }
}

HeightMapAirspaceOptions height_map_airspace_options(const ParameterSet& params) {
  return height_map_option_schema().read(params);
}

HeightMapAirspace::HeightMapAirspace(const HeightMap& surface, const HeightMapAirspaceOptions& options, Geofence geofence)
    : options_(options), geofence_(std::move(geofence)), proxy_cell_(surface.cell_size) {
  const auto start = std::chrono::steady_clock::now();
  options_.check();
  if (surface.width < 1 || surface.height < 1 || surface.count_valid() == 0)
    throw InputError("height-map airspace: the proxy height map is empty");
  HeightMap heights = surface;
  fill_invalid(heights, heights.height_range().first);

  const double target = options_.cell_size_m > 0 ? options_.cell_size_m
                                                 : std::max(surface.cell_size, options_.min_distance_m / 5.0);
  coarsening_ = std::max(1, static_cast<int>(std::lround(target / surface.cell_size)));
  HeightMap grid = coarsening_ > 1 ? block_max(heights, coarsening_) : heights;
  const int margin = static_cast<int>(std::ceil(options_.bounds_margin_m / grid.cell_size - 1e-9));
  if (margin > 0) grid = extend_clamped(grid, margin);

  // The ground below the drone: the opening of the surface (ground_model.h), which keeps the
  // terrain's slopes and removes buildings, where the minimum alone would drop a slope by its
  // whole window and measure the ceiling from the bottom of a valley.
  ground_ = grid;
  const int window = static_cast<int>(std::ceil(options_.ground_window_m / grid.cell_size));
  ground_.z = square_filter(square_filter(grid.z, grid.width, grid.height, window, true), grid.width, grid.height,
                            window, false);
  lower_ = dilate_ball(grid, options_.min_distance_m);
  ceiling_ = ground_;
  for (std::size_t k = 0; k < lower_.z.size(); ++k) {
    lower_.z[k] = std::max(lower_.z[k], static_cast<float>(ground_.z[k] + options_.floor_above_ground_m));
    ceiling_.z[k] = static_cast<float>(ground_.z[k] + options_.ceiling_above_ground_m);
  }
  const auto lower_range = lower_.height_range();
  const auto ceiling_range = ceiling_.height_range();
  bounds_ = Box3d(Vec3d(lower_.origin.x(), lower_.origin.y(), lower_range.first),
                  Vec3d(lower_.max_x(), lower_.max_y(), std::max(ceiling_range.second, lower_range.first)));
  build_pyramid();
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void HeightMapAirspace::build_pyramid() {
  Level base;
  base.width = lower_.width;
  base.height = lower_.height;
  base.max_lower = lower_.z;
  base.min_ceiling = ceiling_.z;
  pyramid_.push_back(std::move(base));
  while (pyramid_.back().width > 1 || pyramid_.back().height > 1) {
    const Level& fine = pyramid_.back();
    Level coarse;
    coarse.width = (fine.width + 1) / 2;
    coarse.height = (fine.height + 1) / 2;
    coarse.max_lower.assign(static_cast<std::size_t>(coarse.width) * coarse.height, -std::numeric_limits<float>::infinity());
    coarse.min_ceiling.assign(coarse.max_lower.size(), std::numeric_limits<float>::infinity());
    for (int j = 0; j < fine.height; ++j)
      for (int i = 0; i < fine.width; ++i) {
        const std::size_t f = static_cast<std::size_t>(j) * fine.width + i;
        const std::size_t c = static_cast<std::size_t>(j / 2) * coarse.width + i / 2;
        coarse.max_lower[c] = std::max(coarse.max_lower[c], fine.max_lower[f]);
        coarse.min_ceiling[c] = std::min(coarse.min_ceiling[c], fine.min_ceiling[f]);
      }
    pyramid_.push_back(std::move(coarse));
  }
}

std::pair<int, int> HeightMapAirspace::cell_of(const Vec2d& xy) const {
  return {std::clamp(lower_.column_of(xy.x()), 0, lower_.width - 1), std::clamp(lower_.row_of(xy.y()), 0, lower_.height - 1)};
}

double HeightMapAirspace::signed_margin(const Vec3d& p) const {
  double m = std::min({p.x() - bounds_.min().x(), bounds_.max().x() - p.x(), p.y() - bounds_.min().y(),
                       bounds_.max().y() - p.y()});
  if (m >= 0) {
    const auto [i, j] = cell_of(p.head<2>());
    m = std::min({m, p.z() - lower_.at(i, j), ceiling_.at(i, j) - p.z()});
  }
  if (!geofence_.empty()) m = std::min(m, geofence_.clearance(p.head<2>()));
  return m;
}

bool HeightMapAirspace::is_safe(const Vec3d& p) const { return p.allFinite() && signed_margin(p) >= 0; }

double HeightMapAirspace::grid_clearance(const Vec3d& p, double best) const {
  const Vec2d xy = p.head<2>();
  const double c = lower_.cell_size;
  // Lower bound on the distance from p to the unsafe columns of node (level, I, J).
  auto bound = [&](int level, int I, int J) {
    const Level& L = pyramid_[level];
    const std::size_t k = static_cast<std::size_t>(J) * L.width + I;
    const int span = 1 << level;
    const double x0 = lower_.origin.x() + I * span * c, y0 = lower_.origin.y() + J * span * c;
    const double x1 = lower_.origin.x() + std::min((I + 1) * span, lower_.width) * c;
    const double y1 = lower_.origin.y() + std::min((J + 1) * span, lower_.height) * c;
    const double d = rect_distance(xy, x0, y0, x1, y1);
    const double dz = std::max(0.0, std::min(p.z() - L.max_lower[k], L.min_ceiling[k] - p.z()));
    return std::sqrt(d * d + dz * dz);
  };
  struct Frame {
    int level, I, J;
  };
  std::vector<Frame> stack = {{static_cast<int>(pyramid_.size()) - 1, 0, 0}};
  while (!stack.empty()) {
    const Frame f = stack.back();
    stack.pop_back();
    const double b = bound(f.level, f.I, f.J);
    if (b >= best) continue;
    if (f.level == 0) {
      best = b;  // exact for a single cell
      continue;
    }
    const Level& child = pyramid_[f.level - 1];
    std::array<std::pair<double, Frame>, 4> children;
    int n = 0;
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const int I = 2 * f.I + di, J = 2 * f.J + dj;
        if (I < child.width && J < child.height) children[n++] = {bound(f.level - 1, I, J), Frame{f.level - 1, I, J}};
      }
    // Push the farthest first so the nearest is explored first and tightens `best` early.
    for (int a = 1; a < n; ++a)  // insertion sort of at most four, by decreasing bound
      for (int k = a; k > 0 && children[k - 1].first < children[k].first; --k) std::swap(children[k - 1], children[k]);
    for (int k = 0; k < n; ++k)
      if (children[k].first < best) stack.push_back(children[k].second);
  }
  return best;
}

double HeightMapAirspace::clearance(const Vec3d& p) const {
  if (!p.allFinite()) return -kInf;
  const double margin = signed_margin(p);
  if (margin < 0) return margin;
  // Horizontal distances to the box walls and the geofence bound the answer from above.
  double best = std::min({p.x() - bounds_.min().x(), bounds_.max().x() - p.x(), p.y() - bounds_.min().y(),
                          bounds_.max().y() - p.y()});
  if (!geofence_.empty()) best = std::min(best, geofence_.clearance(p.head<2>()));
  return grid_clearance(p, best);
}

bool HeightMapAirspace::is_segment_safe(const Vec3d& a, const Vec3d& b) const {
  if (!is_safe(a) || !is_safe(b)) return false;  // the box is convex: the segment stays inside
  if (!geofence_.empty() && !geofence_.allows_segment(a.head<2>(), b.head<2>())) return false;
  const double c = lower_.cell_size;
  const double ua = (a.x() - lower_.origin.x()) / c, va = (a.y() - lower_.origin.y()) / c;
  const double du = (b.x() - a.x()) / c, dv = (b.y() - a.y()) / c;
  auto [i, j] = cell_of(a.head<2>());
  const auto [i_end, j_end] = cell_of(b.head<2>());
  const int step_i = du > 0 ? 1 : -1, step_j = dv > 0 ? 1 : -1;
  double t_max_u = du != 0 ? ((du > 0 ? i + 1 : i) - ua) / du : kInf;
  double t_max_v = dv != 0 ? ((dv > 0 ? j + 1 : j) - va) / dv : kInf;
  const double t_delta_u = du != 0 ? 1.0 / std::abs(du) : kInf, t_delta_v = dv != 0 ? 1.0 / std::abs(dv) : kInf;
  double t = 0;
  const int max_steps = lower_.width + lower_.height + 4;
  for (int steps = 0; steps <= max_steps; ++steps) {
    const bool last = i == i_end && j == j_end;
    const double t_next = last ? 1.0 : std::min({t_max_u, t_max_v, 1.0});
    // The segment's height range over [t, t_next] (linear in t) must fit the cell's safe interval.
    const double z0 = a.z() + t * (b.z() - a.z()), z1 = a.z() + t_next * (b.z() - a.z());
    if (std::min(z0, z1) < lower_.at(i, j) || std::max(z0, z1) > ceiling_.at(i, j)) return false;
    if (t_next >= 1.0) return true;
    if (t_max_u <= t_max_v) {
      i = std::clamp(i + step_i, 0, lower_.width - 1);
      t = t_max_u;
      t_max_u += t_delta_u;
    } else {
      j = std::clamp(j + step_j, 0, lower_.height - 1);
      t = t_max_v;
      t_max_v += t_delta_v;
    }
  }
  return false;  // did not reach the end cell (cannot happen for finite input): refuse
}

double HeightMapAirspace::ground_height(const Vec2d& xy) const {
  const auto [i, j] = cell_of(xy);
  return ground_.at(i, j);
}

std::string HeightMapAirspace::description() const {
  std::ostringstream s;
  s << "height-map airspace (§4.1): " << lower_.width << "x" << lower_.height << " cells of " << lower_.cell_size
    << " m, min distance " << options_.min_distance_m << " m, floor " << options_.floor_above_ground_m
    << " m and ceiling " << options_.ceiling_above_ground_m << " m above ground";
  if (!geofence_.empty())
    s << ", geofence " << geofence_.include.size() << " include / " << geofence_.exclude.size() << " exclude polygons";
  return s.str();
}

nlohmann::json HeightMapAirspace::statistics() const {
  std::size_t bytes = (lower_.z.size() + ceiling_.z.size() + ground_.z.size()) * sizeof(float);
  for (const Level& l : pyramid_) bytes += (l.max_lower.size() + l.min_ceiling.size()) * sizeof(float);
  return {{"model", "height_map"},
          {"cells", lower_.num_cells()},
          {"width", lower_.width},
          {"height", lower_.height},
          {"cell_size_m", lower_.cell_size},
          {"proxy_cell_size_m", proxy_cell_},
          {"coarsening", coarsening_},
          {"min_distance_m", options_.min_distance_m},
          {"ceiling_above_ground_m", options_.ceiling_above_ground_m},
          {"floor_above_ground_m", options_.floor_above_ground_m},
          {"bounds_margin_m", options_.bounds_margin_m},
          {"geofence_include", geofence_.include.size()},
          {"geofence_exclude", geofence_.exclude.size()},
          {"bounds", {bounds_.min().x(), bounds_.min().y(), bounds_.min().z(), bounds_.max().x(), bounds_.max().y(), bounds_.max().z()}},
          {"memory_bytes", bytes},
          {"build_time_s", build_seconds_}};
}

TriangleMesh HeightMapAirspace::boundary_mesh() const {
  return mesh_height_map(lower_, HeightMapMeshOptions{0.0, true}).mesh;
}

}  // namespace reconplan::proxy
