#include "reconplan/proxy/proxy_builder.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <spdlog/spdlog.h>

#include "reconplan/geometry/mesh_io.h"
#include "reconplan/io/point_cloud_io.h"
#include "reconplan/proxy/cityjson_reader.h"
#include "reconplan/proxy/dsm_io.h"
#include "reconplan/proxy/height_map_filters.h"
#include "reconplan/proxy/height_map_mesher.h"
#include "reconplan/proxy/height_map_raster.h"
#include "reconplan/util/error.h"

namespace reconplan::proxy {
namespace {

constexpr double kDefaultNadirGsd = 0.1;  // metres; see proxy_schema()

struct SourceName {
  ProxySource source;
  const char* name;
};
constexpr SourceName kSources[] = {{ProxySource::NadirCapture, "nadir_capture"},
                                   {ProxySource::Mesh, "mesh"},
                                   {ProxySource::PointCloud, "point_cloud"},
                                   {ProxySource::Dsm, "dsm"},
                                   {ProxySource::CityJson, "cityjson"}};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Builds the proxy mesh of a height map of maxima: filtering and hole filling of §4.1, then the
/// watertight mesher. Fills proxy.mesh, proxy.height_map and the grid statistics.
void height_map_proxy(HeightMap map, const ProxyOptions& options, bool median, bool fill, Proxy& proxy) {
  nlohmann::json& grid = proxy.statistics["grid"];
  grid["width"] = map.width;
  grid["height"] = map.height;
  grid["cells"] = map.num_cells();
  grid["cell_size_m"] = map.cell_size;
  const std::size_t valid = map.count_valid();
  grid["valid_cells"] = valid;
  if (valid == 0) throw InputError("proxy: no data falls into the height map");
  if (median) map = median_filter_3x3(map);
  grid["median_filter"] = median;
  if (fill) {
    const HoleFillStats stats = fill_holes(map);
    grid["holes_filled"] = stats.filled;
    grid["hole_fill_passes"] = stats.passes;
  }
  // What hole filling cannot reach (or everything, without it) becomes ground: the lowest height.
  const std::size_t grounded = fill_invalid(map, map.height_range().first);
  grid["filled_with_ground"] = grounded;
  if (grounded > 0)
    spdlog::info("proxy: {} of {} cells had no data and were set to the lowest height", grounded, map.num_cells());

  HeightMapMeshOptions mesh_options;
  mesh_options.discontinuity_m = options.discontinuity_m > 0 ? options.discontinuity_m : 3.0 * map.cell_size;
  mesh_options.simplify = options.simplify;
  MeshedHeightMap meshed = mesh_height_map(map, mesh_options);
  grid["saddles_raised"] = meshed.saddles_raised;
  grid["discontinuity_m"] = mesh_options.discontinuity_m;
  proxy.statistics["triangles"] = {{"unsimplified", meshed.triangles_unsimplified},
                                   {"simplified", meshed.mesh.num_triangles()}};
  proxy.mesh = std::move(meshed.mesh);
  proxy.height_map = std::move(meshed.surface_max);
}

HeightMap grid_for_mesh(const TriangleMesh& mesh, double cell, const ProxyOptions& options, const std::string& what) {
  const Box3f box = bounding_box(mesh);
  return grid_covering(box.min().head<2>().cast<double>(), box.max().head<2>().cast<double>(), cell,
                       options.max_cells, what);
}

/// A proxy that is a given mesh (mesh and cityjson sources): the mesh itself, or its height-map
/// proxy with `remesh`; the airspace's height field is the exact maximum per closed cell.
void mesh_proxy(TriangleMesh mesh, const ProxyOptions& options, const std::string& what, Proxy& proxy) {
  validate_mesh(mesh, what);
  if (mesh.empty()) throw InputError(what + ": the mesh has no triangles");
  const Box3f box = bounding_box(mesh);
  const double area = std::max(1e-6, double(box.sizes().x()) * box.sizes().y());
  const double cell = options.cell_size_m > 0 ? options.cell_size_m : std::max(0.25, std::sqrt(area / 4e6));
  HeightMap map = grid_for_mesh(mesh, cell, options, what);
  rasterize_mesh_max(map, mesh, 0.0);
  proxy.statistics["input_triangles"] = mesh.num_triangles();
  // Cells the mesh does not cover hold nothing to avoid but unknown terrain: they become the
  // lowest surface (as the ground plane of a city model would be). Hole filling from the
  // neighbours would spread roofs into the streets of a mesh without ground.
  if (options.remesh) {
    height_map_proxy(std::move(map), options, false, false, proxy);
    return;
  }
  nlohmann::json& grid = proxy.statistics["grid"];
  grid["width"] = map.width;
  grid["height"] = map.height;
  grid["cells"] = map.num_cells();
  grid["cell_size_m"] = map.cell_size;
  grid["valid_cells"] = map.count_valid();
  grid["filled_with_ground"] = fill_invalid(map, map.height_range().first);
  proxy.statistics["triangles"] = {{"unsimplified", mesh.num_triangles()}, {"simplified", mesh.num_triangles()}};
  proxy.mesh = std::move(mesh);
  proxy.height_map = std::move(map);
}

void nadir_capture(const TriangleMesh& scene, const ProxyOptions& options, Proxy& proxy) {
  validate_mesh(scene, "scene");
  if (scene.empty()) throw InputError("proxy: the scene mesh is empty, there is nothing to capture");
  const double gsd = options.gsd_m > 0 ? options.gsd_m : kDefaultNadirGsd;
  const double cell = options.cell_size_m > 0 ? options.cell_size_m : 2.0 * gsd;
  proxy.statistics["gsd_m"] = gsd;
  HeightMap map = grid_for_mesh(scene, cell, options, "nadir capture of the scene");
  // A camera looking straight down sees the highest surface of each cell; walls exactly on a cell
  // border are seen by neither side (inset), overhangs hide what is below them.
  rasterize_mesh_max(map, scene, 1e-3);
  proxy.statistics["input_triangles"] = scene.num_triangles();
  height_map_proxy(std::move(map), options, options.median_filter, options.fill_holes, proxy);
}

/// The CRS a file names: WKT, an EPSG code ("EPSG:32631") or another definition PROJ reads
/// ("EPSG:32631+5773"), kept as written (Georeference::definition()).
void set_crs(Georeference& georeference, const std::string& crs) {
  const bool wkt = crs.find('[') != std::string::npos;
  georeference.epsg = parse_epsg_code(crs);
  georeference.wkt = wkt ? crs : std::string();
  georeference.crs_name = wkt ? std::string() : crs;
}

/// A mesh file in double precision, shifted to its centre after the file's own offset.
TriangleMesh read_mesh_shifted(const std::filesystem::path& path, Georeference& georeference) {
  Vec3d shift;
  TriangleMesh mesh = read_mesh(path, shift);
  georeference.origin += shift;
  return mesh;
}

void point_cloud_proxy(const ProxyOptions& options, Proxy& proxy) {
  const std::string what = options.path.string();
  PointCloud cloud = read_point_cloud(options.path);  // PLY or LAS, shifted in double (local_frame.h)
  if (cloud.positions.empty()) throw InputError(what + ": the point cloud has no points");
  std::vector<Vec3f> points;
  points.reserve(cloud.positions.size());
  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3f& p : cloud.positions)
    if (p.allFinite()) {
      points.push_back(p);
      lo = lo.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
    }
  if (points.empty())
    throw InputError(what + ": none of the " + std::to_string(cloud.positions.size()) +
                     " points has finite coordinates (all NaN or infinite)");
  proxy.statistics["points"] = points.size();
  proxy.statistics["points_dropped_nonfinite"] = cloud.positions.size() - points.size();
  // The reader's shift to the cloud's centre comes after the file's own offset (proxy.crs_offset).
  proxy.georeference.origin += cloud.origin;
  if (!cloud.crs.empty()) {
    if (options.crs.empty()) {
      set_crs(proxy.georeference, cloud.crs);
    } else if (options.crs != cloud.crs) {
      spdlog::warn("proxy: the point cloud's reference system {} is replaced by proxy.crs = {}", cloud.crs, options.crs);
    }
  }
  const Vec2d extent = (hi - lo).head<2>();
  if (!(extent.x() > 1e-6) || !(extent.y() > 1e-6))
    throw InputError(what + ": the point cloud covers no area (extent " + std::to_string(extent.x()) + " m x " +
                     std::to_string(extent.y()) + " m); a nadir cloud must spread over x and y");

  double gsd = options.gsd_m;
  std::string gsd_source = "given";
  if (gsd <= 0 && cloud.value_name == "scale" && cloud.values.size() == cloud.positions.size()) {
    std::vector<float> scales;  // MVE-style clouds carry each point's footprint
    for (float s : cloud.values)
      if (std::isfinite(s) && s > 0) scales.push_back(s);
    if (!scales.empty()) {
      std::nth_element(scales.begin(), scales.begin() + scales.size() / 2, scales.end());
      gsd = scales[scales.size() / 2];
      gsd_source = "median point scale";
    }
  }
  if (gsd <= 0) {
    gsd = median_point_spacing(points);
    gsd_source = "median point spacing";
  }
  if (!(gsd > 0)) {
    gsd = std::sqrt(extent.x() * extent.y() / static_cast<double>(points.size()));
    gsd_source = "mean point spacing";
  }
  const double cell = options.cell_size_m > 0 ? options.cell_size_m : 2.0 * gsd;
  proxy.statistics["gsd_m"] = gsd;
  proxy.statistics["gsd_source"] = gsd_source;
  spdlog::info("proxy: {} points, GSD {:.3f} m ({}), cell {:.3f} m", points.size(), gsd, gsd_source, cell);
  HeightMap map = grid_covering(lo.head<2>(), hi.head<2>(), cell, options.max_cells, what);
  rasterize_points_max(map, points);
  height_map_proxy(std::move(map), options, options.median_filter, options.fill_holes, proxy);
}

void dsm_proxy(const ProxyOptions& options, Proxy& proxy) {
  const std::string what = options.path.string();
  DsmRaster raster = read_dsm(options.path, options.max_cells);
  std::vector<Vec3d> crs_points;
  crs_points.reserve(raster.values.size());
  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int row = 0; row < raster.height; ++row)
    for (int col = 0; col < raster.width; ++col) {
      const float z = raster.values[static_cast<std::size_t>(row) * raster.width + col];
      if (!std::isfinite(z)) continue;
      const Vec2d xy = raster.pixel_center(col, row);
      crs_points.emplace_back(xy.x(), xy.y(), z);
      lo = lo.cwiseMin(crs_points.back());
      hi = hi.cwiseMax(crs_points.back());
    }
  if (crs_points.empty()) throw InputError(what + ": every pixel of the raster is no-data");
  proxy.georeference = raster.georeference;
  proxy.georeference.origin = local_origin_for(lo, hi);
  std::vector<Vec3f> points;
  points.reserve(crs_points.size());
  for (const Vec3d& p : crs_points) points.push_back((p - proxy.georeference.origin).cast<float>());
  const double cell = options.cell_size_m > 0 ? options.cell_size_m : raster.pixel_size();
  proxy.statistics["raster"] = {{"width", raster.width}, {"height", raster.height},
                                {"pixel_size_m", raster.pixel_size()}, {"nodata_pixels", raster.nodata_pixels}};
  HeightMap map = grid_covering((lo - proxy.georeference.origin).head<2>(), (hi - proxy.georeference.origin).head<2>(),
                                cell, options.max_cells, what);
  rasterize_points_max(map, points);
  height_map_proxy(std::move(map), options, options.median_filter, options.fill_holes, proxy);
}


/// proxy.crs and proxy.crs_offset: the reference system of an input that has none of its own (or
/// a wrong one).
void apply_crs_option(const ProxyOptions& options, Proxy& proxy) {
  if (options.source == ProxySource::Mesh || options.source == ProxySource::PointCloud)
    proxy.georeference.origin = options.crs_offset;
  if (options.crs.empty()) return;
  if (proxy.georeference.known() && proxy.georeference.definition() != options.crs)
    spdlog::warn("proxy: the input's reference system {} is replaced by proxy.crs = {}",
                 proxy.georeference.crs_name.empty() ? proxy.georeference.definition() : proxy.georeference.crs_name,
                 options.crs);
  proxy.georeference.crs_name = options.crs;
  proxy.georeference.epsg = parse_epsg_code(options.crs);
  proxy.georeference.wkt.clear();
}

}  // namespace

const char* proxy_source_name(ProxySource source) {
  for (const auto& s : kSources)
    if (s.source == source) return s.name;
  return "?";
}

void ProxyOptions::check() const {
  auto bad = [](const std::string& field, const std::string& why) { throw ConfigError("proxy: " + field + " " + why); };
  if (!crs_offset.allFinite()) bad("crs_offset", "must be three finite numbers");
  if (crs_offset != Vec3d::Zero() && source != ProxySource::Mesh && source != ProxySource::PointCloud)
    bad("crs_offset", "applies to mesh and point_cloud inputs only (a dsm or cityjson is in CRS coordinates)");
  if (source != ProxySource::NadirCapture && path.empty())
    bad("path", std::string("is required for source ") + proxy_source_name(source));
  if (!(cell_size_m >= 0)) bad("cell_size_m", "must be >= 0 (0: automatic)");
  if (!(gsd_m >= 0)) bad("gsd_m", "must be >= 0 (0: automatic)");
  if (!(discontinuity_m >= 0)) bad("discontinuity_m", "must be >= 0 (0: three cells)");
  if (!(ground_margin_m >= 0)) bad("ground_margin_m", "must be >= 0");
  if (max_cells < 1) bad("max_cells", "must be >= 1");
}

ParameterSchema proxy_schema() {
  ParameterSchema s;
  std::vector<std::string> names;
  for (const auto& n : kSources) names.emplace_back(n.name);
  s.text("source", "nadir_capture").one_of(names)
      .describe("what the proxy is built from: nadir_capture (of the built-in scene), mesh, point_cloud, dsm, cityjson");
  s.text("path", "").describe("input file for mesh (OBJ/PLY/OFF), point_cloud (PLY or LAS), dsm (GeoTIFF, any GDAL raster), cityjson");
  s.real("cell_size_m", 0.0).range(0.0, 1000.0).with_unit("m")
      .describe("height map cell; 0 = 2 x gsd (nadir_capture, point_cloud), the pixel size (dsm), automatic (mesh, cityjson)");
  s.real("gsd_m", 0.0).range(0.0, 100.0).with_unit("m")
      .describe("median ground sampling distance of the nadir capture; 0 = 0.1 (nadir_capture) or estimated (point_cloud)");
  s.text("lod", "").describe("cityjson: level of detail to use (e.g. 2 or 1.2); empty = each building's highest");
  s.boolean("median_filter", true).describe("3x3 median filter of the height map against outliers");
  s.boolean("fill_holes", true).describe("fill cells without data from their neighbours");
  s.real("discontinuity_m", 0.0).range(0.0, 1000.0).with_unit("m")
      .describe("height step between cells meshed as a vertical wall; 0 = three cells");
  s.boolean("simplify", true).describe("merge flat regions of the height-map mesh into large polygons");
  s.boolean("remesh", false).describe("mesh, cityjson: use the height-map proxy of the input instead of the input");
  s.real("ground_margin_m", 10.0).range(0.0, 10000.0).with_unit("m")
      .describe("cityjson: the ground plane extends this far beyond the buildings");
  s.integer("max_cells", 50'000'000).range(1, 2'000'000'000).describe("largest height map allowed (memory guard)");
  s.text("crs", "").describe("reference system of the input (EPSG:32631, EPSG:32631+5773, a WKT): needed by mesh and "
                             "point_cloud inputs for lat/lon missions; replaces a dsm's or cityjson's own");
  s.real_list("crs_offset", {0.0, 0.0, 0.0}).with_unit("m")
      .describe("mesh, point_cloud: CRS coordinates of the file's (0, 0, 0), for models exported with an offset");
  return s;
}

ProxyOptions proxy_options(const ParameterSet& params, const std::filesystem::path& base_dir) {
  ProxyOptions o;
  const std::string& source = params.get_string("source");
  for (const auto& s : kSources)
    if (source == s.name) o.source = s.source;
  const std::string& path = params.get_string("path");
  if (!path.empty()) {
    o.path = path;
    if (o.path.is_relative() && !base_dir.empty()) o.path = base_dir / o.path;
  }
  if (o.source != ProxySource::NadirCapture && o.path.empty())
    params.fail("source", "source '" + source + "' needs `path:` (the input file)");
  if (o.source == ProxySource::NadirCapture && !path.empty())
    params.fail("path", "path is given but source is nadir_capture; set source to mesh, point_cloud, dsm or cityjson");
  o.cell_size_m = params.get_real("cell_size_m");
  o.gsd_m = params.get_real("gsd_m");
  o.lod = params.get_string("lod");
  o.median_filter = params.get_bool("median_filter");
  o.fill_holes = params.get_bool("fill_holes");
  o.discontinuity_m = params.get_real("discontinuity_m");
  o.simplify = params.get_bool("simplify");
  o.remesh = params.get_bool("remesh");
  o.ground_margin_m = params.get_real("ground_margin_m");
  o.max_cells = params.get_int("max_cells");
  o.crs = params.get_string("crs");
  const std::vector<double>& offset = params.get_real_list("crs_offset");
  if (offset.size() != 3) params.fail("crs_offset", "proxy.crs_offset needs three numbers [x, y, z] (CRS metres)");
  o.crs_offset = Vec3d(offset[0], offset[1], offset[2]);
  if (o.crs_offset != Vec3d::Zero() && o.source != ProxySource::Mesh && o.source != ProxySource::PointCloud)
    params.fail("crs_offset", "proxy.crs_offset applies to mesh and point_cloud inputs only (a " + source +
                                  " is in CRS coordinates already)");
  o.check();
  return o;
}

Proxy build_proxy(const ProxyOptions& options, const TriangleMesh* scene) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  Proxy proxy;
  proxy.statistics["source"] = proxy_source_name(options.source);
  proxy.statistics["path"] = options.path.string();
  switch (options.source) {
    case ProxySource::NadirCapture:
      if (!scene)
        throw ConfigError("proxy: source nadir_capture needs a built-in scene (scene.preset); for a file set "
                          "proxy.source to mesh, point_cloud, dsm or cityjson");
      nadir_capture(*scene, options, proxy);
      break;
    case ProxySource::PointCloud:
      apply_crs_option(options, proxy);
      point_cloud_proxy(options, proxy);
      break;
    case ProxySource::Dsm:
      dsm_proxy(options, proxy);
      apply_crs_option(options, proxy);
      break;
    case ProxySource::Mesh:
      apply_crs_option(options, proxy);
      mesh_proxy(read_mesh_shifted(options.path, proxy.georeference), options, options.path.string(), proxy);
      break;
    case ProxySource::CityJson: {
      CityJsonOptions city_options;
      city_options.lod = options.lod;
      city_options.ground_margin_m = options.ground_margin_m;
      CityModel model = read_cityjson(options.path, city_options);
      proxy.georeference = model.georeference;
      proxy.statistics["cityjson"] = {{"version", model.version},     {"buildings", model.buildings},
                                      {"surfaces", model.surfaces},   {"skipped_surfaces", model.skipped_surfaces},
                                      {"lods", model.lods_available}, {"lod", options.lod.empty() ? "highest" : options.lod}};
      mesh_proxy(std::move(model.mesh), options, options.path.string(), proxy);
      apply_crs_option(options, proxy);
      break;
    }
  }
  proxy.statistics["vertices"] = proxy.mesh.num_vertices();
  proxy.statistics["time_s"] = seconds_since(start);
  proxy.statistics["peak_memory_mb"] = static_cast<double>(peak_memory_bytes()) / (1024.0 * 1024.0);
  proxy.statistics["georeference"] = proxy.georeference.to_json();
  spdlog::info("proxy ({}): {} triangles ({} before simplification), {}x{} cells, {:.2f} s",
               proxy_source_name(options.source), proxy.mesh.num_triangles(),
               proxy.statistics["triangles"]["unsimplified"].get<std::size_t>(), proxy.height_map.width,
               proxy.height_map.height, proxy.statistics["time_s"].get<double>());
  return proxy;
}

std::unique_ptr<HeightMapAirspace> build_height_map_airspace(const Proxy& proxy, const HeightMapAirspaceOptions& options) {
  Geofence fence;
  if (!options.geofence_file.empty()) fence = read_geofence(options.geofence_file, proxy.georeference);
  return std::make_unique<HeightMapAirspace>(proxy.height_map, options, std::move(fence));
}

std::size_t peak_memory_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

}  // namespace reconplan::proxy
