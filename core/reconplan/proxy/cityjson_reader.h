#pragma once
// CityJSON city models (1.0, 1.1, 2.0) → one triangle mesh of their buildings plus a ground plane.
// Vertices are decoded with the file's `transform` (integer vertices × scale + translate) where it
// has one; `metadata.referenceSystem` is kept. Of each city object the geometry of the selected
// LoD is used (by default its highest); Solid, MultiSolid, CompositeSolid, MultiSurface and
// CompositeSurface geometries are read, polygons with holes are triangulated by ear clipping with
// hole bridges. Buildings are the objects of type Building, BuildingPart, BuildingInstallation,
// BuildingConstructiveElement; bridges and OtherConstruction count as well (all stand on the
// ground and must be avoided). Other types (terrain, vegetation, roads, ...) are skipped: the
// ground plane stands in for the terrain.
#include <filesystem>
#include <string>
#include <vector>

#include "reconplan/geometry/mesh.h"
#include "reconplan/proxy/georeference.h"

namespace reconplan::proxy {

struct CityJsonOptions {
  std::string lod;               ///< e.g. "2" or "1.2"; empty: each object's highest LoD
  double ground_margin_m = 10;   ///< the ground plane extends this far beyond the buildings
  bool ground_plane = true;
};

struct CityModel {
  TriangleMesh mesh;               ///< local coordinates (CRS − georeference.origin)
  Georeference georeference;
  std::string version;
  std::vector<std::string> lods_available;  ///< over all buildings, sorted
  std::size_t buildings = 0;       ///< objects that contributed geometry
  std::size_t surfaces = 0;        ///< polygons triangulated
  std::size_t skipped_surfaces = 0;   ///< degenerate or untriangulable polygons (logged)
  std::size_t skipped_geometries = 0; ///< geometry instances (templates), unknown types
  double ground_z = 0;             ///< height of the ground plane (lowest building vertex), CRS
};

/// Throws InputError with the path and the reason: unreadable or invalid JSON, not CityJSON,
/// unsupported version, vertex indices out of range, no buildings, no geometry at the LoD asked for.
CityModel read_cityjson(const std::filesystem::path& path, const CityJsonOptions& options = {});

}  // namespace reconplan::proxy
