#pragma once
// Geofences: vertical prisms over polygons in the (x, y) plane. A drone must be inside at least
// one inclusion polygon (if there are any) and outside every exclusion polygon.
#include <filesystem>
#include <vector>

#include "reconplan/geometry/types.h"
#include "reconplan/proxy/georeference.h"

namespace reconplan::proxy {

struct Geofence {
  using Polygon = std::vector<Vec2d>;  ///< a simple ring, either orientation, not closed
  std::vector<Polygon> include;
  std::vector<Polygon> exclude;

  bool empty() const { return include.empty() && exclude.empty(); }
  bool allows(const Vec2d& p) const;
  /// > 0 where allowed: a lower bound on the horizontal distance to a forbidden point; ≤ 0 where
  /// forbidden (minus the distance to the nearest boundary that would make it allowed).
  double clearance(const Vec2d& p) const;
  /// Conservative: true only if every point of the segment is allowed (it must stay inside one
  /// inclusion polygon and touch no exclusion polygon).
  bool allows_segment(const Vec2d& a, const Vec2d& b) const;
};

/// True if p lies inside the simple ring (even-odd rule; either orientation, not closed).
bool inside_polygon(const std::vector<Vec2d>& ring, const Vec2d& p);

/// Reads a GeoJSON FeatureCollection of Polygon / MultiPolygon features, each with a property
/// "kind": "include" or "exclude", in the coordinates of the input data (its CRS, or local metres
/// for inputs without one); they are shifted into the local frame with `georeference.origin`.
/// Holes of inclusion polygons become exclusion polygons, holes of exclusion polygons are ignored
/// (conservative). Throws InputError on malformed files.
Geofence read_geofence(const std::filesystem::path& path, const Georeference& georeference);

}  // namespace reconplan::proxy
