#pragma once
// Initial camera networks (paper §4.2, §5 and Fig. 11):
//   - nadir grid: flight lines along north over the scene's footprint at an altitude above the
//     ground below each view (the airspace's ground model; without an airspace the footprint's
//     lowest point), spaced by the image footprint and the forward/side overlaps (80/80 default);
//   - oblique grid for N views: 20 % nadir and 20 % pitched 45° towards each of north, east, south
//     and west (each group a uniform grid, the oblique ones shifted back so that they look at the
//     scene);
//   - N "uniformly distributed" nadir views on a regular grid over the footprint.
// With an airspace, every view is moved into the safe airspace (lifted first, then lowered, then
// shifted sideways by growing rings); views that cannot be made safe are dropped with a warning
// and counted.
#include <cstddef>
#include <functional>
#include <vector>

#include "reconplan/airspace/airspace.h"
#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"

namespace reconplan {

struct NetworkArea {
  Box3d bounds;             ///< x, y: the footprint to cover; z.min: the ground height
  /// The area of interest: only views looking at a point inside it are kept; empty: all.
  std::function<bool(const Vec2d&)> inside;
};

struct NadirGridOptions {
  double altitude_m = 25.0;       ///< above the ground; ignored if target_gsd_m > 0
  double target_gsd_m = 0.0;      ///< > 0: the altitude whose nadir GSD this is
  double forward_overlap = 0.8;   ///< along the flight lines (image height)
  double side_overlap = 0.8;      ///< between flight lines (image width)
};

struct InitialNetwork {
  std::vector<ViewPose> views;
  std::size_t dropped = 0;   ///< views that could not be moved into the safe airspace
  std::size_t moved = 0;     ///< views moved to become safe
};

/// The altitude of the options (from the GSD if given). Throws ConfigError for bad values.
double network_altitude(const NadirGridOptions& options, const Camera& camera);

InitialNetwork nadir_grid(const NetworkArea& area, const Camera& camera, const NadirGridOptions& options,
                          const Airspace* airspace = nullptr);
/// Paper Fig. 11: `count` views, 20 % nadir and 20 % at 45° towards each cardinal direction.
InitialNetwork oblique_grid(const NetworkArea& area, std::size_t count, double altitude_m,
                            const Airspace* airspace = nullptr);
/// `count` nadir views on a regular grid over the footprint.
InitialNetwork uniform_nadir(const NetworkArea& area, std::size_t count, double altitude_m,
                             const Airspace* airspace = nullptr);

/// `count` points of a regular grid over the rectangle (cell centres, rows along x).
std::vector<Vec2d> grid_points(const Vec2d& lo, const Vec2d& hi, std::size_t count);
/// Moves the view into the safe airspace; false if no safe position was found nearby.
bool make_safe(ViewPose& view, const Airspace& airspace);

}  // namespace reconplan
