#pragma once
// The height-map airspace of §4.1 (issue 4): a drone may be wherever it is
//   - above the proxy's height map dilated by a ball of radius min_distance_m (so at least that
//     far from every surface of the proxy),
//   - at least floor_above_ground_m and at most ceiling_above_ground_m above the ground (the
//     morphological opening of the surface with a square window of half-width ground_window_m:
//     the terrain without buildings; ground_model.h),
//   - inside the height map's extent grown by bounds_margin_m (the grown border repeats the edge
//     heights), and inside/outside the geofence polygons.
//
// Representation: a grid of cells of size height_map_cell_m. Cell J is safe for heights in
// [lower_J, ceiling_J]. lower_J is an upper bound of the exact dilation over the whole cell: the
// proxy heights are first coarsened by block maximum (columns only grow), then dilated with the
// cell-to-cell gap distance (see dilate_ball), so every safe point keeps min_distance_m to every
// point of the proxy (the price: up to about two cells of extra horizontal margin).
//
// clearance() is exact for this piecewise-constant model, hence a true lower bound on the distance
// to the unsafe region: a max/min pyramid over the grid bounds the distance to the unsafe columns
// of whole blocks of cells, and branch-and-bound finds the nearest; the box and the geofence add
// their exact horizontal distances. is_segment_safe() is exact as well: it walks the cells the
// segment crosses (cells it only touches at a border count too) and checks the segment's height
// range in each against [lower, ceiling], plus the geofence.
//
// Config section `airspace` with `model: height_map`: the limits shared with the min-distance
// model (airspace_limits.h) and height_map_cell_m, geofence_file; docs/parameters.md lists them.
#include <filesystem>
#include <vector>

#include "reconplan/airspace/airspace.h"
#include "reconplan/airspace/airspace_limits.h"
#include "reconplan/config/parameters.h"
#include "reconplan/geometry/mesh.h"
#include "reconplan/proxy/geofence.h"
#include "reconplan/proxy/height_map.h"

namespace reconplan::proxy {

struct HeightMapAirspaceOptions : AirspaceLimits {
  double cell_size_m = 0;               ///< airspace grid cell; 0: max(proxy cell, min_distance/5)
  std::filesystem::path geofence_file;  ///< GeoJSON; empty: no geofence

  /// Throws ConfigError naming the bad field.
  void check() const;
};

/// Adds height_map_cell_m and geofence_file (ground_window_m is shared with the min-distance model) to the airspace section's schema.
void add_height_map_airspace_parameters(ParameterSchema& schema);
/// Reads the options from a section bound against airspace_schema() plus the parameters above.
HeightMapAirspaceOptions height_map_airspace_options(const ParameterSet& params);

class HeightMapAirspace final : public Airspace {
 public:
  /// `surface`: the proxy's height field (e.g. Proxy::height_map), every point of the proxy lying
  /// in some column cell × (−∞, height]; invalid cells count as the lowest height. `geofence` in
  /// local coordinates. Throws InputError for an empty height map.
  HeightMapAirspace(const HeightMap& surface, const HeightMapAirspaceOptions& options, Geofence geofence = {});

  bool is_safe(const Vec3d& p) const override;
  double clearance(const Vec3d& p) const override;
  bool is_segment_safe(const Vec3d& a, const Vec3d& b) const override;
  Box3d bounds() const override { return bounds_; }
  double ground_height(const Vec2d& xy) const override;
  std::string description() const override;
  nlohmann::json statistics() const override;

  /// The lowest safe height per cell (dilated height map, raised to the floor).
  const HeightMap& lower_limit() const { return lower_; }
  const HeightMap& ceiling() const { return ceiling_; }
  const HeightMap& ground() const { return ground_; }
  const Geofence& geofence() const { return geofence_; }
  const HeightMapAirspaceOptions& options() const { return options_; }
  /// The closed surface bounding the unsafe region from above (the dilated height map), for viewing.
  TriangleMesh boundary_mesh() const;

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<float> max_lower, min_ceiling;
  };
  /// Cell of p (clamped into the grid: callers check the box first).
  std::pair<int, int> cell_of(const Vec2d& xy) const;
  double signed_margin(const Vec3d& p) const;
  double grid_clearance(const Vec3d& p, double best) const;
  void build_pyramid();

  HeightMapAirspaceOptions options_;
  Geofence geofence_;
  HeightMap lower_, ceiling_, ground_;
  std::vector<Level> pyramid_;  ///< level 0 = the grid
  Box3d bounds_;
  double build_seconds_ = 0;
  int coarsening_ = 1;
  double proxy_cell_ = 0;
};

}  // namespace reconplan::proxy
