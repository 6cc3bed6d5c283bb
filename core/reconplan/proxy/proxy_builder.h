#pragma once
// The scene proxy of §4.1 from any input: a simulated nadir capture of a built-in scene, a
// triangle mesh, a nadir point cloud, a DSM raster or a CityJSON city model. Every input gives a
// proxy mesh (what the planner samples and ray-casts), a conservative height field of that mesh
// (what the height-map airspace dilates) and the georeference of the local frame.
//
// Config section `proxy`: ProxyOptions (docs/parameters.md lists its keys).
//
// What the airspace keeps clear of (Proxy::obstacle_mesh()) is the unfiltered data: every CityJSON
// object whatever `targets` says, and for height-map sources the cell maxima of the input before
// the median filter (the filtered proxy is what planning samples and ray-casts). The ground below
// the drone (Proxy::ground) comes from the building bases of a CityJSON model without TINRelief;
// for every other input the airspace estimates it from the obstacles' top surface.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/airspace/ground_model.h"
#include "reconplan/config/parameters.h"
#include "reconplan/geometry/mesh.h"
#include "reconplan/proxy/area_of_interest.h"
#include "reconplan/proxy/georeference.h"
#include "reconplan/proxy/height_map.h"
#include "reconplan/proxy/height_map_airspace.h"

namespace reconplan::proxy {

enum class ProxySource { NadirCapture, Mesh, PointCloud, Dsm, CityJson };
const char* proxy_source_name(ProxySource source);

struct ProxyOptions {
  ProxySource source = ProxySource::NadirCapture;
  std::filesystem::path path;     ///< input file (every source but NadirCapture)
  double cell_size_m = 0;         ///< 0: automatic (2 x gsd, the DSM's pixel, or from the mesh)
  double gsd_m = 0;               ///< 0: 0.1 m for a nadir capture, estimated for a point cloud
  std::string lod;                ///< CityJSON LoD; empty: highest
  bool median_filter = true;
  bool drop_noise = true;         ///< point_cloud: leave out ASPRS classes 7 (low noise) and 18 (high noise)
  bool fill_holes = true;
  double discontinuity_m = 0;     ///< 0: three cells
  bool simplify = true;
  bool remesh = false;
  double ground_margin_m = 10;
  std::int64_t max_cells = 50'000'000;
  std::string crs;                      ///< empty: the input's own (dsm, cityjson) or none
  Vec3d crs_offset = Vec3d::Zero();     ///< mesh, point_cloud: CRS coordinates of the file's origin
  std::vector<std::string> targets = {"Building", "Bridge", "OtherConstruction"};  ///< cityjson: sampled types
  std::filesystem::path area_of_interest;  ///< GeoJSON; empty: none
  double target_buffer_m = 0;              ///< cityjson: > 0: area of interest around the targets

  /// Throws ConfigError naming the bad field.
  void check() const;
};

ParameterSchema proxy_schema();
/// Options from a section bound against proxy_schema(). `base_dir` resolves a relative `path`
/// (the directory of the config file); empty: the working directory.
ProxyOptions proxy_options(const ParameterSet& params, const std::filesystem::path& base_dir = {});

struct Proxy {
  TriangleMesh mesh;          ///< the proxy, local coordinates (x east, y north, z up)
  /// What the airspace avoids where it differs from `mesh` (the unfiltered maxima of a height-map
  /// source); empty: `mesh` itself.
  TriangleMesh obstacles;
  /// Per triangle of `mesh`: 1 where planning samples it (proxy.targets); empty: every triangle.
  std::vector<std::uint8_t> target_triangles;
  /// The ground below the drone where the input defines it; empty: the airspace estimates it.
  GroundGrid ground;
  AreaOfInterest area_of_interest;  ///< empty: everywhere
  HeightMap height_map;       ///< every point of obstacle_mesh() lies in some column cell × (−∞, height]
  Georeference georeference;  ///< the local frame on Earth (origin zero and unknown CRS for built-in scenes)
  nlohmann::json statistics;  ///< cells, triangles before/after simplification, time, memory

  const TriangleMesh& obstacle_mesh() const { return obstacles.empty() ? mesh : obstacles; }
};

/// Builds the proxy. `scene` is the ground-truth mesh of a built-in scene and is needed (only)
/// for ProxySource::NadirCapture. Throws InputError for unusable inputs (with the file and what is
/// wrong), ConfigError for inconsistent options.
Proxy build_proxy(const ProxyOptions& options, const TriangleMesh* scene = nullptr);

/// The height-map airspace of a proxy, reading the geofence file (in the input's coordinates).
std::unique_ptr<HeightMapAirspace> build_height_map_airspace(const Proxy& proxy, const HeightMapAirspaceOptions& options);

/// Peak resident memory of this process so far, in bytes (0 where unknown).
std::size_t peak_memory_bytes();

}  // namespace reconplan::proxy

namespace reconplan {
// The `proxy:` section's schema next to the other sections' schemas (scene_schema(), ...).
using proxy::proxy_schema;
}  // namespace reconplan
