#pragma once
// The first airspace model (issue 6): a drone may be wherever it is
//   - at least `min_distance_m` from every surface of the obstacle mesh and not inside a closed
//     solid,
//   - between a floor and a ceiling given as heights above the ground below it (a GroundGrid,
//     ground_model.h: the terrain, not the lowest point of the scene; issue 16),
//   - inside the scene's footprint grown by `bounds_margin_m`.
// clearance() is the minimum of (surface distance − min distance) and lower bounds on the
// distances to the floor, ceiling and bound surfaces: a lower bound on the distance to the unsafe
// region, so the sphere tracing of Airspace::is_segment_safe is exact. The floor and ceiling
// distances divide the vertical gap by sqrt(1 + L²) with L the steepest ground slope near the
// point (within one grid spacing) or overall, whichever gives more: a steep terrace wall far away
// does not slow down the segment tests elsewhere.
//
// The obstacle mesh is what clearance is guaranteed against: for the proxy builder's inputs the
// unfiltered data (every CityJSON object, the raw DSM / cloud maxima; see proxy_builder.h).
//
// Config section `airspace` (configs/default.yaml): airspace_limits.h; docs/parameters.md lists it.
#include <memory>
#include <string>
#include <vector>

#include "reconplan/airspace/airspace.h"
#include "reconplan/airspace/airspace_limits.h"
#include "reconplan/airspace/ground_model.h"
#include "reconplan/config/parameters.h"
#include "reconplan/geometry/mesh.h"
#include "reconplan/geometry/triangle_bvh.h"

namespace reconplan {

struct MinDistanceAirspaceOptions : AirspaceLimits {
  double ground_cell_m = 5;  ///< resolution of the ground height grid (estimated ground; not a config key)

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
  /// `obstacles` must not be empty (InputError otherwise); the airspace keeps its own BVH.
  /// `ground`: the ground below the drone; empty: estimated from the obstacles (the opening of
  /// their top surface, sampled by vertical rays every ground_cell_m, at most 1024 per side).
  MinDistanceAirspace(const TriangleMesh& obstacles, const MinDistanceAirspaceOptions& options,
                      GroundGrid ground = {});

  bool is_safe(const Vec3d& p) const override;
  double clearance(const Vec3d& p) const override;
  Box3d bounds() const override { return bounds_; }
  double ground_height(const Vec2d& xy) const override;
  std::string description() const override;
  nlohmann::json statistics() const override;

  const MinDistanceAirspaceOptions& options() const { return options_; }
  const GroundGrid& ground() const { return ground_; }
  /// True if p lies inside a closed solid of the proxy (first hit upwards is a back face).
  bool is_inside_solid(const Vec3d& p) const;

 private:
  /// The top surface of the obstacles at grid nodes over their footprint grown by the margin.
  GroundGrid top_surface_grid(const TriangleMesh& obstacles) const;
  /// Distance from p to the floor, ceiling and bound surfaces (≤ 0 outside), a lower bound on
  /// the distance to the unsafe region they define.
  double plane_clearance(const Vec3d& p) const;
  /// Lower bound on the Euclidean distance to the surface ground + offset from a point `gap`
  /// metres above it (vertically) at xy.
  double ground_distance(const Vec2d& xy, double gap) const;

  MinDistanceAirspaceOptions options_;
  std::unique_ptr<TriangleBvh> bvh_;
  std::vector<Vec3f> triangle_normals_;  ///< by original triangle id (inside test)
  Box3d bounds_;
  GroundGrid ground_;
  GroundSlopes slopes_;
};

}  // namespace reconplan
