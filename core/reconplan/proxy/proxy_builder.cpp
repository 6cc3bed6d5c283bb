#include "reconplan/proxy/proxy_builder.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include <spdlog/spdlog.h>

#include "reconplan/airspace/ground_sources.h"
#include "reconplan/config/option_schema.h"
#include "reconplan/io/mesh_io.h"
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
  // The filter is for sampling: the airspace keeps the maxima it removes (issue 16).
  HeightMap raw;
  if (median) {
    raw = map;
    map = median_filter_3x3(map);
  }
  grid["median_filter"] = median;
  if (fill) {
    const HoleFillStats stats = fill_holes(map);
    grid["holes_filled"] = stats.filled;
    grid["hole_fill_passes"] = stats.passes;
    if (median) fill_holes(raw);
  }
  // What hole filling cannot reach (or everything, without it) becomes ground: the lowest height.
  const float lowest = median ? std::min(map.height_range().first, raw.height_range().first) : map.height_range().first;
  const std::size_t grounded = fill_invalid(map, lowest);
  grid["filled_with_ground"] = grounded;
  if (grounded > 0)
    spdlog::info("proxy: {} of {} cells had no data and were set to the lowest height", grounded, map.num_cells());

  HeightMapMeshOptions mesh_options;
  mesh_options.discontinuity_m = options.discontinuity_m > 0 ? options.discontinuity_m : 3.0 * map.cell_size;
  mesh_options.simplify = options.simplify;
  std::size_t maxima_kept = 0;
  if (median) {
    fill_invalid(raw, lowest);
    for (std::size_t k = 0; k < raw.z.size(); ++k) {
      if (raw.z[k] > map.z[k]) ++maxima_kept;
      raw.z[k] = std::max(raw.z[k], map.z[k]);
    }
  }
  grid["obstacle_cells_above_filtered"] = maxima_kept;
  MeshedHeightMap meshed = mesh_height_map(map, mesh_options);
  grid["saddles_raised"] = meshed.saddles_raised;
  grid["discontinuity_m"] = mesh_options.discontinuity_m;
  proxy.statistics["triangles"] = {{"unsimplified", meshed.triangles_unsimplified},
                                   {"simplified", meshed.mesh.num_triangles()}};
  proxy.mesh = std::move(meshed.mesh);
  proxy.height_map = std::move(meshed.surface_max);
  if (maxima_kept > 0) {
    spdlog::info("proxy: the median filter lowered {} cells; the airspace keeps clear of their unfiltered maxima",
                 maxima_kept);
    MeshedHeightMap obstacles = mesh_height_map(raw, mesh_options);
    proxy.statistics["obstacle_triangles"] = obstacles.mesh.num_triangles();
    proxy.obstacles = std::move(obstacles.mesh);
    proxy.height_map = std::move(obstacles.surface_max);
  }
}

/// The ground of a city model without terrain: its objects' bases, interpolated by inverse
/// distance weighting (power 2) on a grid of at most 256 × 256 nodes over the mesh. Bases are
/// first reduced to the lowest per cell of a 64 × 64 grid, so the cost stays bounded.
GroundGrid ground_from_bases(const std::vector<GroundPoint>& bases, const Box3f& box) {
  GroundGrid g;
  if (bases.empty()) return g;
  const Vec2d lo = box.min().head<2>().cast<double>(), hi = box.max().head<2>().cast<double>();
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  std::vector<GroundPoint> points = bases;
  if (points.size() > 4096) {
    const double bucket = std::max(extent / 64.0, 1e-6);
    std::map<std::pair<int, int>, GroundPoint> lowest;
    for (const GroundPoint& b : bases) {
      const std::pair<int, int> key(static_cast<int>((b.xy.x() - lo.x()) / bucket), static_cast<int>((b.xy.y() - lo.y()) / bucket));
      auto [it, inserted] = lowest.try_emplace(key, b);
      if (!inserted && b.z < it->second.z) it->second = b;
    }
    points.clear();
    for (const auto& [key, b] : lowest) points.push_back(b);
  }
  g.spacing = std::max(5.0, extent / 255.0);
  g.origin = lo;
  g.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / g.spacing)) + 1;
  g.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / g.spacing)) + 1;
  g.heights.resize(static_cast<std::size_t>(g.nx) * g.ny);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const Vec2d node = g.origin + g.spacing * Vec2d(i, j);
      double weights = 0.0, sum = 0.0;
      for (const GroundPoint& b : points) {
        const double d2 = (b.xy - node).squaredNorm() + 1e-6;
        weights += 1.0 / d2;
        sum += b.z / d2;
      }
      g.at(i, j) = static_cast<float>(sum / weights);
    }
  g.source = "bases of " + std::to_string(bases.size()) + " city objects, inverse distance weighted";
  return g;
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

/// The ground of a classified cloud: its ASPRS class-2 (ground) points, where there are enough of
/// them to describe terrain; empty otherwise (the airspace then estimates it from the surface).
GroundGrid ground_from_ground_class(const PointCloud& cloud, const Vec3d& lo, const Vec3d& hi, Proxy& proxy) {
  constexpr std::uint8_t kAsprsGround = 2;
  constexpr std::size_t kMinimumGroundPoints = 16;
  std::vector<Vec3f> ground;
  for (std::size_t k = 0; k < cloud.positions.size(); ++k)
    if (cloud.classes[k] == kAsprsGround && cloud.positions[k].allFinite()) ground.push_back(cloud.positions[k]);
  proxy.statistics["ground_class_points"] = ground.size();
  if (ground.size() < kMinimumGroundPoints) {
    if (!ground.empty())
      spdlog::info("proxy: only {} ground-class points; the ground is estimated from the surface", ground.size());
    return {};
  }
  const Vec2d lo2 = lo.head<2>(), hi2 = hi.head<2>();
  return ground_from_points(ground, lo2, hi2, ground_grid_spacing(lo2, hi2, 2.0),
                            "ground class (ASPRS 2) of the point cloud, " + std::to_string(ground.size()) + " points");
}

void point_cloud_proxy(const ProxyOptions& options, Proxy& proxy) {
  const std::string what = options.path.string();
  PointCloud cloud = read_point_cloud(options.path);  // PLY or LAS, shifted in double (local_frame.h)
  if (cloud.positions.empty())
    throw InputError(what + ": the point cloud has no points" +
                     (cloud.withheld ? " (all " + std::to_string(cloud.withheld) + " are flagged withheld, i.e. deleted)"
                                     : std::string()));
  // Noise returns (a bird, a cloud, multipath below the ground) are not surfaces: kept, a single
  // high-noise point would stand as a column in the height map.
  constexpr std::uint8_t kAsprsLowNoise = 7, kAsprsHighNoise = 18;
  const bool classified = cloud.classes.size() == cloud.positions.size();
  std::vector<Vec3f> points;
  points.reserve(cloud.positions.size());
  std::size_t noise = 0, nonfinite = 0;
  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t k = 0; k < cloud.positions.size(); ++k) {
    const Vec3f& p = cloud.positions[k];
    if (!p.allFinite()) {
      ++nonfinite;
    } else if (options.drop_noise && classified &&
               (cloud.classes[k] == kAsprsLowNoise || cloud.classes[k] == kAsprsHighNoise)) {
      ++noise;
    } else {
      points.push_back(p);
      lo = lo.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
    }
  }
  if (points.empty())
    throw InputError(what + ": none of the " + std::to_string(cloud.positions.size()) + " points is usable (" +
                     std::to_string(nonfinite) + " not finite, " + std::to_string(noise) +
                     " classified as noise, dropped by proxy.drop_noise)");
  if (noise || cloud.withheld)
    spdlog::info("proxy: left out {} noise points (ASPRS classes 7 and 18; proxy.drop_noise) and {} withheld points",
                 noise, cloud.withheld);
  proxy.statistics["points"] = points.size();
  proxy.statistics["points_dropped_noise"] = noise;
  proxy.statistics["points_withheld"] = cloud.withheld;
  if (cloud.classes.size() == cloud.positions.size()) proxy.ground = ground_from_ground_class(cloud, lo, hi, proxy);
  proxy.statistics["points_dropped_nonfinite"] = nonfinite;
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

namespace {

std::string join_targets(const std::vector<std::string>& targets) {
  std::string out;
  for (const auto& t : targets) out += (out.empty() ? "" : ",") + t;
  return out;
}

std::vector<std::string> split_targets(const std::string& text) {
  std::vector<std::string> targets;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) targets.push_back(item);
  }
  return targets;
}

const OptionSchema<ProxyOptions>& proxy_option_schema() {
  static const OptionSchema<ProxyOptions> schema = [] {
    using O = ProxyOptions;
    OptionSchema<O> s;
    std::vector<std::pair<std::string, ProxySource>> sources;
    for (const auto& n : kSources) sources.emplace_back(n.name, n.source);
    s.field("source", &O::source, sources)
        .describe("what the proxy is built from: nadir_capture (of the built-in scene), mesh, point_cloud, dsm, cityjson");
    s.field("path", &O::path)
        .describe("input file for mesh (OBJ/PLY/OFF), point_cloud (PLY or LAS), dsm (GeoTIFF, any GDAL raster), "
                  "cityjson; relative to the config file");
    s.field("cell_size_m", &O::cell_size_m).range(0.0, 1000.0).with_unit("m")
        .describe("height map cell; 0 = 2 x gsd (nadir_capture, point_cloud), the pixel size (dsm), automatic (mesh, "
                  "cityjson)");
    s.field("gsd_m", &O::gsd_m).range(0.0, 100.0).with_unit("m")
        .describe("median ground sampling distance of the nadir capture; 0 = 0.1 (nadir_capture) or estimated "
                  "(point_cloud)");
    s.field("lod", &O::lod).describe("cityjson: level of detail to use (e.g. 2 or 1.2); empty = each building's highest");
    s.field("median_filter", &O::median_filter).describe("3x3 median filter of the height map against outliers");
    s.field("drop_noise", &O::drop_noise)
        .describe("point_cloud: leave out points classified as noise (ASPRS classes 7 low noise and 18 high noise: "
                  "birds, clouds, multipath returns); false keeps them, as obstacles too");
    s.field("fill_holes", &O::fill_holes)
        .describe("fill cells without data from their neighbours (§4.1); mesh and cityjson inputs set uncovered cells "
                  "to their lowest height instead");
    s.field("discontinuity_m", &O::discontinuity_m).range(0.0, 1000.0).with_unit("m")
        .describe("height step between cells meshed as a vertical wall; 0 = three cells");
    s.field("simplify", &O::simplify).describe("merge flat regions of the height-map mesh into large polygons");
    s.field("remesh", &O::remesh).describe("mesh, cityjson: use the height-map proxy of the input instead of the input");
    s.field("ground_margin_m", &O::ground_margin_m).range(0.0, 10000.0).with_unit("m")
        .describe("cityjson: the ground plane extends this far beyond the buildings");
    s.field("max_cells", &O::max_cells).range(1, 2'000'000'000).describe("largest height map allowed (memory guard)");
    s.field("crs", &O::crs)
        .describe("reference system of the input (EPSG:32631, EPSG:32631+5773, a WKT): needed by mesh and "
                  "point_cloud inputs for lat/lon missions; replaces a dsm's or cityjson's own");
    s.converted(
         "crs_offset", [](O& o) -> Vec3d& { return o.crs_offset; },
         [](const Vec3d& v) { return std::vector<double>{v.x(), v.y(), v.z()}; },
         [](const std::vector<double>& v) {
           if (v.size() != 3) throw ConfigError("proxy.crs_offset needs three numbers [x, y, z] (CRS metres)");
           return Vec3d(v[0], v[1], v[2]);
         })
        .with_unit("m")
        .describe("mesh, point_cloud: CRS coordinates of the file's (0, 0, 0), for models exported with an offset");
    s.field("area_of_interest", &O::area_of_interest)
        .describe("GeoJSON polygon(s) in the input's CRS or WGS84 lon/lat: samples and initial views inside, "
                  "obstacles from everywhere");
    s.field("target_buffer_m", &O::target_buffer_m).range(0.0, 100000.0).with_unit("m")
        .describe("cityjson: > 0 = the area of interest is the target objects' footprints grown by this");
    s.converted("targets", [](O& o) -> std::vector<std::string>& { return o.targets; }, join_targets, split_targets)
        .describe("cityjson: comma-separated object types planning samples (a name matches the types it prefixes; "
                  "ground = the synthetic ground plane; all); every object is an obstacle whatever this says");
    s.rule("source", [](const O& o) {
      return o.source != ProxySource::NadirCapture && o.path.empty()
                 ? "source '" + std::string(proxy_source_name(o.source)) + "' needs `path:` (the input file)"
                 : std::string();
    });
    s.rule("path", [](const O& o) {
      return o.source == ProxySource::NadirCapture && !o.path.empty()
                 ? "path is given but source is nadir_capture; set source to mesh, point_cloud, dsm or cityjson"
                 : std::string();
    });
    s.rule("crs_offset", [](const O& o) {
      return o.crs_offset != Vec3d::Zero() && o.source != ProxySource::Mesh && o.source != ProxySource::PointCloud
                 ? "proxy.crs_offset applies to mesh and point_cloud inputs only (a " +
                       std::string(proxy_source_name(o.source)) + " is in CRS coordinates already)"
                 : std::string();
    });
    s.rule("target_buffer_m", [](const O& o) {
      if (o.target_buffer_m > 0 && o.source != ProxySource::CityJson)
        return std::string("target_buffer_m applies to cityjson models; for other inputs set area_of_interest");
      if (o.target_buffer_m > 0 && !o.area_of_interest.empty())
        return std::string("target_buffer_m and area_of_interest are both set; choose one");
      return std::string();
    });
    s.rule("targets", [](const O& o) {
      return o.targets.empty() ? "targets must name at least one CityJSON type (e.g. Building) or all" : std::string();
    });
    return s;
  }();
  return schema;
}

}  // namespace

void ProxyOptions::check() const { proxy_option_schema().check(*this, "proxy"); }

ParameterSchema proxy_schema() { return proxy_option_schema().schema(); }

ProxyOptions proxy_options(const ParameterSet& params, const std::filesystem::path& base_dir) {
  ProxyOptions o = proxy_option_schema().read(params);
  // Paths written in a config file are relative to that file.
  if (o.path.is_relative() && !o.path.empty() && !base_dir.empty()) o.path = base_dir / o.path;
  if (o.area_of_interest.is_relative() && !o.area_of_interest.empty() && !base_dir.empty())
    o.area_of_interest = base_dir / o.area_of_interest;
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
      city_options.targets = options.targets;
      CityModel model = read_cityjson(options.path, city_options);
      proxy.georeference = model.georeference;
      proxy.statistics["cityjson"] = {{"version", model.version},     {"buildings", model.buildings},
                                      {"surfaces", model.surfaces},   {"skipped_surfaces", model.skipped_surfaces},
                                      {"skipped_geometries", model.skipped_geometries},
                                      {"lods", model.lods_available}, {"lod", options.lod.empty() ? "highest" : options.lod},
                                      {"objects_by_type", model.objects_by_type},
                                      {"triangles_by_type", model.triangles_by_type},
                                      {"targets", options.targets}};
      if (model.has_terrain) {
        const Box3f box = bounding_box(model.mesh);
        const Vec2d lo = box.min().head<2>().cast<double>(), hi = box.max().head<2>().cast<double>();
        proxy.ground = ground_from_triangles(model.mesh, model.terrain_triangles, lo, hi, ground_grid_spacing(lo, hi, 2.0),
                                             "TINRelief of " + std::to_string(model.terrain_triangles.size()) +
                                                 " triangles");
      } else {
        proxy.ground = ground_from_bases(model.object_bases, bounding_box(model.mesh));
      }
      if (!proxy.ground.empty()) proxy.statistics["ground"] = proxy.ground.source;
      std::vector<std::uint8_t> targets = std::move(model.target_triangles);
      mesh_proxy(std::move(model.mesh), options, options.path.string(), proxy);
      apply_crs_option(options, proxy);
      if (!options.remesh) proxy.target_triangles = std::move(targets);  // a remeshed proxy has no types
      if (options.target_buffer_m > 0) {
        for (const Eigen::AlignedBox2d& f : model.target_footprints) {
          const Vec2d lo = f.min() - Vec2d::Constant(options.target_buffer_m);
          const Vec2d hi = f.max() + Vec2d::Constant(options.target_buffer_m);
          proxy.area_of_interest.add({lo, Vec2d(hi.x(), lo.y()), hi, Vec2d(lo.x(), hi.y())});
        }
        proxy.area_of_interest.set_description(std::to_string(model.target_footprints.size()) +
                                               " target footprints grown by " +
                                               std::to_string(options.target_buffer_m) + " m");
      }
      break;
    }
  }
  if (!options.area_of_interest.empty())
    proxy.area_of_interest = read_area_of_interest(options.area_of_interest, proxy.georeference);
  if (!proxy.area_of_interest.empty()) {
    const double area = proxy.area_of_interest.area_m2();
    proxy.statistics["area_of_interest"] = {{"description", proxy.area_of_interest.description()},
                                            {"polygons", proxy.area_of_interest.size()}, {"area_m2", area}};
    spdlog::info("proxy: area of interest {} ({:.3f} km2): samples and initial views inside it, obstacles from everywhere",
                 proxy.area_of_interest.description(), area / 1e6);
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
