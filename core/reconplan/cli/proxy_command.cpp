// `reconplan proxy`: builds the scene proxy and the height-map airspace of §4.1 from an input file
// (point cloud, DSM raster, mesh, CityJSON) or from the simulated nadir capture of a built-in
// scene, and writes
//   <out>/proxy.ply          the proxy mesh (local coordinates)
//   <out>/proxy_dsm.tif      its conservative height map as a GeoTIFF (in the input's CRS)
//   <out>/airspace.ply       the boundary of the unsafe region (the dilated height map)
//   <out>/proxy.json         statistics: cells, triangles before/after simplification, time,
//                            memory, georeference, airspace; with --evaluate the roof distances
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "reconplan/cli/command.h"
#include "reconplan/util/file_format.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/pipeline/output_directory.h"
#include "reconplan/proxy/dsm_io.h"
#include "reconplan/proxy/proxy_builder.h"
#include "reconplan/proxy/proxy_evaluation.h"
#include "reconplan/scene/scene_presets.h"
#include "reconplan/util/error.h"
#include "reconplan/util/termination.h"
#include "reconplan/util/text_file.h"

namespace reconplan::cli {
namespace {

struct ProxyCommandOptions {
  std::string input;
  std::string source;  // empty: from the file
  std::string preset;
  std::uint64_t seed = 1;
  std::string output = "out/proxy";
  double cell_size_m = 0, gsd_m = 0, discontinuity_m = 0;
  std::string lod;
  bool no_simplify = false, remesh = false, evaluate = false;
  proxy::HeightMapAirspaceOptions airspace;
  std::string geofence;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// A PLY with faces is a mesh, one without is a point cloud.
bool ply_has_faces(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string() + ": is a directory, not a PLY file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file");
  std::string line;
  while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
    if (line.rfind("element face", 0) == 0) {
      try {
        return std::stoll(line.substr(12)) > 0;
      } catch (const std::exception&) {
        return false;
      }
    }
  }
  return false;
}

proxy::ProxySource source_of(const ProxyCommandOptions& o) {
  if (!o.source.empty()) {
    for (auto s : {proxy::ProxySource::Mesh, proxy::ProxySource::PointCloud, proxy::ProxySource::Dsm,
                   proxy::ProxySource::CityJson})
      if (o.source == proxy::proxy_source_name(s)) return s;
    throw ConfigError("--source: unknown source '" + o.source + "' (mesh, point_cloud, dsm, cityjson)");
  }
  // By content first (a .las must not reach the raster reader), then by extension.
  switch (detect_file_format(o.input)) {
    case FileFormat::Las:
    case FileFormat::Laz: return proxy::ProxySource::PointCloud;  // LAZ: the reader says how to convert it
    case FileFormat::Ply: return ply_has_faces(o.input) ? proxy::ProxySource::Mesh : proxy::ProxySource::PointCloud;
    case FileFormat::Obj:
    case FileFormat::Off: return proxy::ProxySource::Mesh;
    case FileFormat::CityJson: return proxy::ProxySource::CityJson;
    case FileFormat::Tiff: return proxy::ProxySource::Dsm;
    case FileFormat::Unknown: break;
  }
  const std::string ext = lower(std::filesystem::path(o.input).extension().string());
  if (ext == ".json" || ext == ".cityjson" || ext == ".jsonl") return proxy::ProxySource::CityJson;
  // Content not recognised: the extension's reader says what is wrong ("not a PLY file ..."),
  // rather than GDAL saying it cannot read a raster.
  if (ext == ".ply" || ext == ".las" || ext == ".laz") return proxy::ProxySource::PointCloud;
  if (ext == ".obj" || ext == ".off") return proxy::ProxySource::Mesh;
  return proxy::ProxySource::Dsm;  // GeoTIFF and every other raster format GDAL reads
}

void write_json(const std::filesystem::path& path, const nlohmann::json& j) { write_json_file(path, j); }

int run_proxy(const ProxyCommandOptions& o) {
  if (o.input.empty() == o.preset.empty()) throw ConfigError("reconplan proxy: give either --input FILE or --preset NAME");
  if (o.evaluate && o.preset.empty()) throw ConfigError("reconplan proxy: --evaluate needs --preset (a ground truth)");
  proxy::ProxyOptions options;
  options.cell_size_m = o.cell_size_m;
  options.gsd_m = o.gsd_m;
  options.discontinuity_m = o.discontinuity_m;
  options.lod = o.lod;
  options.simplify = !o.no_simplify;
  options.remesh = o.remesh;

  // Written into a staging directory and renamed into place when complete (output_directory.h);
  // proxy.json marks an earlier proxy output that may be replaced.
  StagedOutputDirectory output(o.output, "proxy.json");
  output.refuse_to_replace(o.input, "input");
  output.refuse_to_replace(o.geofence, "geofence");

  std::unique_ptr<UrbanScene> scene;
  if (!o.preset.empty()) {
    spdlog::info("generating scene '{}' (seed {})", o.preset, o.seed);
    scene = std::make_unique<UrbanScene>(generate_scene(scene_preset(o.preset), o.seed));
    options.source = proxy::ProxySource::NadirCapture;
  } else {
    options.source = source_of(o);
    options.path = o.input;
  }
  const auto start = std::chrono::steady_clock::now();
  const proxy::Proxy result = build_proxy(options, scene ? &scene->mesh : nullptr);
  const double proxy_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t proxy_peak = proxy::peak_memory_bytes();

  proxy::HeightMapAirspaceOptions air_options = o.airspace;
  air_options.geofence_file = o.geofence;
  const auto air_start = std::chrono::steady_clock::now();
  const auto airspace = proxy::build_height_map_airspace(result, air_options);
  const double airspace_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - air_start).count();
  const std::size_t total_peak = proxy::peak_memory_bytes();

  const std::filesystem::path& dir = output.staging();
  write_mesh(dir / "proxy.ply", result.mesh);
  write_dsm_geotiff(dir / "proxy_dsm.tif", result.height_map, result.georeference);
  const TriangleMesh boundary = airspace->boundary_mesh();
  write_mesh(dir / "airspace.ply", boundary);

  nlohmann::json stats = result.statistics;
  stats["proxy_time_s"] = proxy_s;
  stats["airspace"] = airspace->statistics();
  stats["airspace"]["time_s"] = airspace_s;
  stats["airspace"]["boundary_triangles"] = boundary.num_triangles();
  stats["peak_memory_mb"] = {{"after_proxy", proxy_peak / 1048576.0}, {"after_airspace", total_peak / 1048576.0}};
  stats["watertight"] = is_watertight(result.mesh);
  if (scene) {
    stats["scene"] = {{"preset", scene->preset}, {"seed", scene->seed}, {"area_m2", scene->area_m2},
                      {"triangles", scene->mesh.num_triangles()}};
    if (o.evaluate) stats["roof_distance"] = proxy::roof_distance(result.mesh, *scene).to_json();
  }
  write_json(dir / "proxy.json", stats);
  Termination::throw_if_cancelled("before the proxy was complete; nothing was written");
  output.commit();

  const auto& grid = stats["grid"];
  std::printf("proxy        %s%s\n", proxy::proxy_source_name(options.source),
              options.path.empty() ? (" of " + o.preset).c_str() : (" " + options.path.string()).c_str());
  std::printf("height map   %d x %d cells of %.3f m\n", result.height_map.width, result.height_map.height,
              result.height_map.cell_size);
  if (grid.contains("valid_cells"))
    std::printf("             %zu cells with data, %zu filled, %zu set to ground\n", grid["valid_cells"].get<std::size_t>(),
                grid.value("holes_filled", std::size_t{0}), grid.value("filled_with_ground", std::size_t{0}));
  std::printf("triangles    %zu (%zu before simplification), %s\n", result.mesh.num_triangles(),
              stats["triangles"]["unsimplified"].get<std::size_t>(),
              stats["watertight"].get<bool>() ? "watertight" : "not watertight");
  std::printf("airspace     %s\n", airspace->description().c_str());
  std::printf("time         proxy %.2f s, airspace %.2f s\n", proxy_s, airspace_s);
  std::printf("memory       peak %.1f MiB after the proxy, %.1f MiB after the airspace\n", proxy_peak / 1048576.0,
              total_peak / 1048576.0);
  if (result.georeference.known())
    std::printf("georef       %s, origin (%.3f, %.3f, %.3f)\n",
                result.georeference.epsg ? fmt::format("EPSG:{}", result.georeference.epsg).c_str()
                : result.georeference.wkt.empty() ? result.georeference.crs_name.c_str() : "WKT",
                result.georeference.origin.x(), result.georeference.origin.y(), result.georeference.origin.z());
  if (stats.contains("roof_distance")) {
    const auto& d = stats["roof_distance"];
    std::printf("roofs        Hausdorff %.3f m (truth->proxy max %.3f mean %.3f, proxy->truth max %.3f mean %.3f)\n",
                d["hausdorff_m"].get<double>(), d["truth_to_proxy_max_m"].get<double>(),
                d["truth_to_proxy_mean_m"].get<double>(), d["proxy_to_truth_max_m"].get<double>(),
                d["proxy_to_truth_mean_m"].get<double>());
  }
  std::printf("written      %s/{proxy.ply, proxy_dsm.tif, airspace.ply, proxy.json}\n", output.target().string().c_str());
  return 0;
}

const CommandRegistration registration(
    "proxy", "Build the scene proxy and the height-map airspace (§4.1) from a capture, DSM, mesh or city model", 25,
    [](CLI::App& app) -> std::function<int()> {
      auto o = std::make_shared<ProxyCommandOptions>();
      app.add_option("--input,-i", o->input, "Point cloud (.ply), DSM raster (.tif, any GDAL format), mesh (.obj/.ply/.off) or CityJSON (.json)");
      app.add_option("--source", o->source, "Force the input type: mesh, point_cloud, dsm, cityjson");
      app.add_option("--preset,-p", o->preset, "Simulated nadir capture of a built-in scene (reconplan scene --list)");
      app.add_option("--seed,-s", o->seed, "Seed of the scene generator")->capture_default_str();
      app.add_option("-o,--output", o->output, "Output directory")->capture_default_str();
      app.add_option("--cell-size-m", o->cell_size_m, "Height map cell (0: automatic)")->check(CLI::NonNegativeNumber);
      app.add_option("--gsd-m", o->gsd_m, "Median GSD of the capture (0: automatic)")->check(CLI::NonNegativeNumber);
      app.add_option("--discontinuity-m", o->discontinuity_m, "Height step meshed as a wall (0: three cells)")
          ->check(CLI::NonNegativeNumber);
      app.add_option("--lod", o->lod, "CityJSON level of detail (default: highest)");
      app.add_flag("--no-simplify", o->no_simplify, "Keep two triangles per cell");
      app.add_flag("--remesh", o->remesh, "Mesh/CityJSON input: use its height-map proxy instead");
      app.add_option("--min-distance-m", o->airspace.min_distance_m, "Airspace: minimum distance to the proxy")
          ->capture_default_str()->check(CLI::NonNegativeNumber);
      app.add_option("--ceiling-m", o->airspace.ceiling_above_ground_m, "Airspace: ceiling above ground")->capture_default_str();
      app.add_option("--floor-m", o->airspace.floor_above_ground_m, "Airspace: floor above ground")->capture_default_str();
      app.add_option("--margin-m", o->airspace.bounds_margin_m, "Airspace: growth of the extent")->capture_default_str();
      app.add_option("--airspace-cell-m", o->airspace.cell_size_m, "Airspace grid cell (0: automatic)")->capture_default_str();
      app.add_option("--geofence", o->geofence, "GeoJSON with include/exclude polygons (input coordinates)");
      app.add_flag("--evaluate", o->evaluate, "With --preset: distances between proxy and true roofs");
      return [o] { return run_proxy(*o); };
    });

}  // namespace
}  // namespace reconplan::cli
