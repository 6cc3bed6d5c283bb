#include "reconplan/planning/initial_views.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <spdlog/spdlog.h>

#include "reconplan/airspace/placement.h"
#include "reconplan/util/error.h"

namespace reconplan {

namespace {

void check_area(const NetworkArea& area) {
  if (area.bounds.isEmpty() || !area.bounds.min().allFinite() || !area.bounds.max().allFinite()) {
    throw InputError("initial views: the scene bounds are empty (no proxy geometry?)");
  }
}

void check_altitude(double altitude_m) {
  if (!(altitude_m > 0.0) || !std::isfinite(altitude_m)) {
    throw ConfigError("initial_views.altitude_m = " + std::to_string(altitude_m) + " must be positive");
  }
}

/// The height the network's altitude is measured from at (x, y): the ground below the drone where
/// there is an airspace (the terrain, issue 16), else the footprint's lowest point.
double ground_below(const NetworkArea& area, const Airspace* airspace, double x, double y) {
  return airspace ? airspace->ground_height(Vec2d(x, y)) : area.bounds.min().z();
}

ViewPose make_view(double x, double y, double z, double yaw, double pitch) {
  ViewPose v;
  v.position = Vec3d(x, y, z);
  v.yaw_deg = yaw;
  v.pitch_deg = pitch;
  return v;
}

InitialNetwork finish(std::vector<ViewPose> views, const Airspace* airspace, const char* what) {
  InitialNetwork net;
  if (!airspace) {
    net.views = std::move(views);
    return net;
  }
  for (ViewPose v : views) {
    const Vec3d before = v.position;
    if (make_safe(v, *airspace)) {
      net.moved += (v.position - before).norm() > 0.0;
      net.views.push_back(v);
    } else {
      ++net.dropped;
    }
  }
  if (net.dropped > 0) {
    spdlog::warn("{}: {} of {} views could not be moved into the safe airspace and were dropped", what, net.dropped,
                 views.size());
  }
  if (net.moved > 0) spdlog::info("{}: {} views moved into the safe airspace", what, net.moved);
  return net;
}

}  // namespace

double network_altitude(const NadirGridOptions& o, const Camera& camera) {
  if (o.target_gsd_m < 0.0 || !std::isfinite(o.target_gsd_m)) {
    throw ConfigError("initial_views.target_gsd_m = " + std::to_string(o.target_gsd_m) + " must be >= 0");
  }
  const double altitude = o.target_gsd_m > 0.0 ? camera.distance_for_gsd(o.target_gsd_m) : o.altitude_m;
  check_altitude(altitude);
  return altitude;
}

std::vector<Vec2d> grid_points(const Vec2d& lo, const Vec2d& hi, std::size_t count) {
  std::vector<Vec2d> out;
  if (count == 0) return out;
  const double w = std::max(hi.x() - lo.x(), 1e-6), h = std::max(hi.y() - lo.y(), 1e-6);
  // Columns and rows with cells as square as possible and at least `count` cells.
  std::size_t nx = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(std::sqrt(count * w / h))));
  nx = std::min(nx, count);
  const std::size_t ny = (count + nx - 1) / nx;
  const std::size_t cells = nx * ny;
  // Take `count` of the cells, spread evenly over the row-major order.
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t c = k * cells / count;
    const std::size_t i = c % nx, j = c / nx;
    out.emplace_back(lo.x() + w * (i + 0.5) / nx, lo.y() + h * (j + 0.5) / ny);
  }
  return out;
}

bool make_safe(ViewPose& view, const Airspace& airspace) {
  // A grid point exactly min_distance_m from a wall (round coordinates in a city model) is safe
  // but on the boundary: it moves like an unsafe one (placement.h).
  if (safe_for_placement(airspace, view.position)) return true;
  const Box3d b = airspace.bounds();
  const double step = 0.5;
  const Vec3d start = view.position;
  auto try_column = [&](const Vec2d& xy) {
    // Up first (obstacles are below a drone), then down (above the ceiling).
    for (double z = start.z(); z <= b.max().z(); z += step) {
      const Vec3d p(xy.x(), xy.y(), z);
      if (safe_for_placement(airspace, p)) return view.position = p, true;
    }
    for (double z = start.z() - step; z >= b.min().z(); z -= step) {
      const Vec3d p(xy.x(), xy.y(), z);
      if (safe_for_placement(airspace, p)) return view.position = p, true;
    }
    return false;
  };
  const Vec2d xy0(std::clamp(start.x(), b.min().x(), b.max().x()), std::clamp(start.y(), b.min().y(), b.max().y()));
  if (try_column(xy0)) return true;
  for (double radius = 2.0; radius <= 20.0; radius += 2.0) {
    const int n = static_cast<int>(std::ceil(2 * std::numbers::pi * radius / 2.0));
    for (int k = 0; k < n; ++k) {
      const double a = 2 * std::numbers::pi * k / n;
      if (try_column(xy0 + radius * Vec2d(std::cos(a), std::sin(a)))) return true;
    }
  }
  view.position = start;
  return false;
}

InitialNetwork nadir_grid(const NetworkArea& area, const Camera& camera, const NadirGridOptions& o,
                          const Airspace* airspace) {
  check_area(area);
  camera.check();
  for (const auto& [name, value] : {std::pair{"forward_overlap", o.forward_overlap}, {"side_overlap", o.side_overlap}}) {
    if (!(value >= 0.0 && value < 1.0)) {
      throw ConfigError(std::string("initial_views.") + name + " = " + std::to_string(value) + " must lie in [0, 1)");
    }
  }
  const double altitude = network_altitude(o, camera);
  // Yaw 0 at nadir: image width along east (x), image height along north (y).
  const double dx = camera.footprint_width_m(altitude) * (1.0 - o.side_overlap);
  const double dy = camera.footprint_height_m(altitude) * (1.0 - o.forward_overlap);
  const Vec3d lo = area.bounds.min(), hi = area.bounds.max();
  const auto nx = static_cast<std::size_t>(std::ceil((hi.x() - lo.x()) / dx)) + 1;
  const auto ny = static_cast<std::size_t>(std::ceil((hi.y() - lo.y()) / dy)) + 1;
  // Views are counted after the area of interest has been applied: a grid over scattered
  // buildings is large, what is kept of it small.
  constexpr std::size_t kMaxViews = 1000000;
  const auto too_many = [&](std::size_t n) {
    return ConfigError("initial_views: the nadir grid would have " + std::to_string(n) +
                       " views; raise altitude_m / target_gsd_m, lower the overlaps" +
                       (area.inside ? "" : " or set an area of interest (proxy.area_of_interest, proxy.target_buffer_m)"));
  };
  if (nx * ny > (area.inside ? 400 * kMaxViews : kMaxViews)) throw too_many(nx * ny);
  const double x0 = 0.5 * (lo.x() + hi.x()) - 0.5 * dx * (nx - 1), y0 = 0.5 * (lo.y() + hi.y()) - 0.5 * dy * (ny - 1);
  std::vector<ViewPose> views;
  for (std::size_t i = 0; i < nx; ++i) {
    // Serpentine flight lines: north on even columns, south on odd ones (the order of a survey).
    for (std::size_t jj = 0; jj < ny; ++jj) {
      const std::size_t j = i % 2 == 0 ? jj : ny - 1 - jj;
      const double x = x0 + dx * i, y = y0 + dy * j;
      if (area.inside && !area.inside(Vec2d(x, y))) continue;
      views.push_back(make_view(x, y, ground_below(area, airspace, x, y) + altitude, 0.0, -90.0));
    }
  }
  if (views.size() > kMaxViews) throw too_many(views.size());
  return finish(std::move(views), airspace, "nadir grid");
}

InitialNetwork oblique_grid(const NetworkArea& area, std::size_t count, double altitude_m, const Airspace* airspace) {
  check_area(area);
  check_altitude(altitude_m);
  if (count < 5) throw ConfigError("initial_views.count = " + std::to_string(count) + ": an oblique grid needs at least 5 views");
  const Vec3d lo = area.bounds.min(), hi = area.bounds.max();
  // A camera at 45° looks at the ground `altitude_m` ahead: shift its grid back by that much.
  struct Group { double yaw, pitch, shift_x, shift_y; };
  const Group groups[5] = {{0, -90, 0, 0},
                           {0, -45, 0, -altitude_m},     // towards north: stand south
                           {90, -45, -altitude_m, 0},    // towards east
                           {180, -45, 0, altitude_m},    // towards south
                           {270, -45, altitude_m, 0}};   // towards west
  std::vector<ViewPose> views;
  for (std::size_t g = 0; g < 5; ++g) {
    const std::size_t n = count / 5 + (g < count % 5 ? 1 : 0);
    const Vec2d shift(groups[g].shift_x, groups[g].shift_y);
    for (const Vec2d& p : grid_points(Vec2d(lo.x(), lo.y()) + shift, Vec2d(hi.x(), hi.y()) + shift, n)) {
      if (area.inside && !area.inside(p - shift)) continue;  // where the view looks
      views.push_back(make_view(p.x(), p.y(), ground_below(area, airspace, p.x(), p.y()) + altitude_m, groups[g].yaw,
                                groups[g].pitch));
    }
  }
  return finish(std::move(views), airspace, "oblique grid");
}

InitialNetwork uniform_nadir(const NetworkArea& area, std::size_t count, double altitude_m, const Airspace* airspace) {
  check_area(area);
  check_altitude(altitude_m);
  if (count == 0) throw ConfigError("initial_views.count must be > 0 for the uniform pattern");
  const Vec3d lo = area.bounds.min(), hi = area.bounds.max();
  std::vector<ViewPose> views;
  for (const Vec2d& p : grid_points(Vec2d(lo.x(), lo.y()), Vec2d(hi.x(), hi.y()), count)) {
    if (area.inside && !area.inside(p)) continue;
    views.push_back(make_view(p.x(), p.y(), ground_below(area, airspace, p.x(), p.y()) + altitude_m, 0.0, -90.0));
  }
  return finish(std::move(views), airspace, "uniform views");
}

}  // namespace reconplan
