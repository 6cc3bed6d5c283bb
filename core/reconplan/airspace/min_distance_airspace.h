#pragma once
// The first airspace model (issue 6): a drone may be wherever it is
//   - at least `min_distance_m` from every surface of the proxy and not inside a closed solid,
//   - between a floor and a ceiling given as heights above the ground below it,
//   - inside the scene's footprint grown by `bounds_margin_m`.
// clearance() is the minimum of (surface distance − min distance) and the distances to the floor,
// ceiling and bound planes: a lower bound on the distance to the unsafe region, so the sphere
// tracing of Airspace::is_segment_safe is exact.
//
// Config section `airspace` (configs/default.yaml):
//
// | parameter              | type | default        | meaning                                      |
// |------------------------|------|----------------|----------------------------------------------|
// | model                  | text | min_distance   | min_distance (this model) or height_map (§4.1)|
// | min_distance_m         | real | 2.5            | minimum distance to any proxy surface        |
// | ceiling_above_ground_m | real | 120            | highest flight altitude above ground         |
// | floor_above_ground_m   | real | 2.5            | lowest flight altitude above ground          |
// | bounds_margin_m        | real | 10             | airspace extends this far beyond the footprint|
#include <memory>
#include <string>
#include <vector>

#include "reconplan/airspace/airspace.h"
#include "reconplan/config/parameters.h"
#include "reconplan/geometry/mesh.h"
#include "reconplan/geometry/triangle_bvh.h"

namespace reconplan {

struct MinDistanceAirspaceOptions {
  double min_distance_m = 2.5;          ///< minimum distance to any surface of the proxy
  double ceiling_above_ground_m = 120;  ///< highest altitude above the ground below
  double floor_above_ground_m = 2.5;    ///< lowest altitude above the ground below
  double bounds_margin_m = 10;          ///< growth of the proxy footprint
  double ground_cell_m = 5;             ///< resolution of the ground height grid

  /// Throws ConfigError naming the bad field (negative distances, floor ≥ ceiling, ...).
  void check() const;
};

/// Adds the min-distance model's parameters to a schema (so a section schema that also holds
/// other models' parameters can be composed).
void add_min_distance_airspace_parameters(ParameterSchema& schema);
/// The schema of the `airspace` config section: `model` (min_distance, height_map) and the
/// min-distance parameters. The height-map model adds its own parameters to this schema.
ParameterSchema airspace_schema();
/// Reads the min-distance options from a section bound against airspace_schema(); range
/// problems between fields (floor ≥ ceiling) are reported at the field's config location.
MinDistanceAirspaceOptions min_distance_airspace_options(const ParameterSet& params);

class MinDistanceAirspace final : public Airspace {
 public:
  /// The proxy must not be empty (InputError otherwise); the airspace keeps its own BVH.
  MinDistanceAirspace(const TriangleMesh& proxy, const MinDistanceAirspaceOptions& options);

  bool is_safe(const Vec3d& p) const override;
  double clearance(const Vec3d& p) const override;
  Box3d bounds() const override { return bounds_; }
  double ground_height(const Vec2d& xy) const override;
  std::string description() const override;
  nlohmann::json statistics() const override;

  const MinDistanceAirspaceOptions& options() const { return options_; }
  /// True if p lies inside a closed solid of the proxy (first hit upwards is a back face).
  bool is_inside_solid(const Vec3d& p) const;

 private:
  void build_ground_grid(const TriangleMesh& proxy);
  /// Distance from p to the floor, ceiling and bound planes (≤ 0 outside), a lower bound on the
  /// distance to the unsafe region they define.
  double plane_clearance(const Vec3d& p) const;

  MinDistanceAirspaceOptions options_;
  std::unique_ptr<TriangleBvh> bvh_;
  std::vector<Vec3f> triangle_normals_;  ///< by original triangle id (inside test)
  Box3d bounds_;
  // Ground height on a regular grid of nodes (bilinear in between).
  Vec2d grid_origin_ = Vec2d::Zero();
  double grid_cell_ = 1.0;
  int grid_nx_ = 1, grid_ny_ = 1;
  std::vector<double> ground_;  ///< grid_nx_ · grid_ny_ node heights, row-major in y
  /// 1/sqrt(1 + L²) for the steepest slope L of the ground grid: turns vertical height above the
  /// floor into a lower bound on the Euclidean distance to it.
  double slope_factor_ = 1.0;
};

}  // namespace reconplan
