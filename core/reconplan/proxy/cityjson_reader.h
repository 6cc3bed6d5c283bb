#pragma once
// CityJSON city models (1.0, 1.1, 2.0) → one triangle mesh of their buildings plus a ground plane.
// A CityJSON file or a CityJSONSeq (.city.jsonl: a header line, then one CityJSONFeature per line).
// Vertices are decoded with the file's `transform` (integer vertices × scale + translate) where it
// has one; `metadata.referenceSystem` is kept. Of each city object the geometry of the selected
// LoD is used (by default its highest); Solid, MultiSolid, CompositeSolid, MultiSurface and
// CompositeSurface geometries are read, and GeometryInstance ones (trees, street furniture, ... as
// `geometry-templates`) are placed at their reference point by their transformation matrix;
// polygons with holes are triangulated by ear clipping with hole bridges. Geometries without
// surfaces (MultiPoint, MultiLineString) are skipped with a warning. Every city object with geometry enters the mesh (vegetation, furniture, generic
// objects, terrain, ...: all must be avoided and all occlude); the `targets` types are the ones
// planning samples, marked per triangle. The synthetic ground plane (type "ground") lies at the
// lowest vertex of the model. Object and triangle counts per type are logged.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "reconplan/geometry/mesh.h"
#include "reconplan/proxy/georeference.h"

namespace reconplan::proxy {

struct CityJsonOptions {
  std::string lod;               ///< e.g. "2" or "1.2"; empty: each object's highest LoD
  double ground_margin_m = 10;   ///< the ground plane extends this far beyond the buildings
  bool ground_plane = true;
  /// Types whose surfaces planning samples: a name matches every type it prefixes ("Building"
  /// matches BuildingPart, BuildingInstallation, ...); "ground" is the synthetic ground plane;
  /// "all" matches everything.
  std::vector<std::string> targets = {"Building", "Bridge", "OtherConstruction"};
};

/// True if `type` is one of `targets` (see CityJsonOptions::targets).
bool is_target_type(const std::string& type, const std::vector<std::string>& targets);

/// A point on the ground: the lowest vertex of an object, at the centre of its footprint.
struct GroundPoint {
  Vec2d xy;  ///< local coordinates
  double z;
};

struct CityModel {
  TriangleMesh mesh;               ///< local coordinates (CRS − georeference.origin)
  Georeference georeference;
  std::string version;
  std::vector<std::string> lods_available;  ///< over all buildings, sorted
  std::vector<std::uint8_t> target_triangles;  ///< per mesh triangle: 1 if of a `targets` type
  std::map<std::string, std::size_t> objects_by_type;    ///< objects that contributed geometry
  std::map<std::string, std::size_t> triangles_by_type;  ///< mesh triangles per type ("ground": the plane)
  std::vector<Eigen::AlignedBox2d> target_footprints;  ///< local (x, y) box of each target object
  std::vector<std::size_t> terrain_triangles;  ///< mesh triangles of TINRelief objects (the ground model)
  std::vector<GroundPoint> object_bases;  ///< of every non-terrain object (ground model without TINRelief)
  bool has_terrain = false;        ///< a TINRelief object contributed geometry
  std::size_t buildings = 0;       ///< target objects that contributed geometry
  std::size_t surfaces = 0;        ///< polygons triangulated
  std::size_t skipped_surfaces = 0;   ///< degenerate or untriangulable polygons (logged)
  std::size_t skipped_geometries = 0; ///< geometries without surfaces: MultiPoint, MultiLineString, unknown
  double ground_z = 0;             ///< height of the ground plane (lowest building vertex), CRS
};

/// Throws InputError with the path and the reason: unreadable or invalid JSON, not CityJSON,
/// unsupported version, vertex indices out of range, no object of a target type (no buildings), no
/// geometry at the LoD asked for.
CityModel read_cityjson(const std::filesystem::path& path, const CityJsonOptions& options = {});

}  // namespace reconplan::proxy
