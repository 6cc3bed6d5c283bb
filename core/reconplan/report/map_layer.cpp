#include "reconplan/report/map_layer.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "reconplan/proxy/geofence.h"
#include "reconplan/util/error.h"
#include "reconplan/util/json_integer.h"

namespace reconplan::report {
namespace {

/// A "nice" grid step (1, 2 or 5 times a power of ten) giving about `lines` lines over `span`;
/// 0 when the span is not a positive finite number (an area with no extent in lon/lat).
double nice_step(double span, int lines) {
  if (!(span > 0) || !std::isfinite(span)) return 0.0;
  const double raw = span / lines;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

std::string degree_label(double value, double step, bool latitude) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  const char hemisphere = latitude ? (value >= 0 ? 'N' : 'S') : (value >= 0 ? 'E' : 'W');
  return fmt::format("{:.{}f}° {}", std::abs(value), decimals, hemisphere);
}

nlohmann::json polygons_json(const std::vector<proxy::Geofence::Polygon>& polygons) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& polygon : polygons) {
    nlohmann::json xy = nlohmann::json::array();
    for (const Vec2d& p : polygon) {
      xy.push_back(p.x());
      xy.push_back(p.y());
    }
    list.push_back(std::move(xy));
  }
  return list;
}

proxy::Georeference georeference_of(const nlohmann::json& j) {
  proxy::Georeference g;
  g.epsg = json_integer_or<int>(j, "epsg", 0, "georeference");
  g.wkt = j.value("wkt", std::string());
  g.crs_name = j.value("crs_name", std::string());
  if (j.contains("origin") && j["origin"].is_array() && j["origin"].size() == 3) {
    g.origin = {j["origin"][0].get<double>(), j["origin"][1].get<double>(), j["origin"][2].get<double>()};
  }
  return g;
}

}  // namespace

nlohmann::json map_layer_json(const GeoFrame& frame, const Vec2d& area_lo, const Vec2d& area_hi, double z,
                              const MapLayerOptions& options) {
  // The lon/lat range over a 5 × 5 grid of the area (edges are not straight in lon/lat).
  constexpr int kGrid = 5;
  Vec2d lon_lat_lo = Vec2d::Constant(1e9), lon_lat_hi = Vec2d::Constant(-1e9);
  std::vector<std::pair<Vec2d, Vec2d>> pairs;  // (lon/lat, local) for the affine fit
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const Vec2d local = area_lo + Vec2d(i, j).cwiseProduct(area_hi - area_lo) / (kGrid - 1);
      const Vec2d ll = frame.lon_lat({local.x(), local.y(), z});
      lon_lat_lo = lon_lat_lo.cwiseMin(ll);
      lon_lat_hi = lon_lat_hi.cwiseMax(ll);
      pairs.emplace_back(ll, local);
    }
  }
  nlohmann::json map;
  map["frame"] = frame.description();
  map["lon_lat_bounds"] = {lon_lat_lo.x(), lon_lat_lo.y(), lon_lat_hi.x(), lon_lat_hi.y()};

  // Grid lines: constant latitude (traced along longitude) and constant longitude.
  // The lines are counted, not stepped to the end: a step below the spacing of doubles at these
  // values would never get there (a fuzzed plan did, with a geodetic origin 4e62 m up).
  const double step = nice_step(std::max(lon_lat_hi.x() - lon_lat_lo.x(), lon_lat_hi.y() - lon_lat_lo.y()), 5);
  nlohmann::json lines = nlohmann::json::array();
  constexpr int kTrace = 16;
  constexpr int kMaxLinesPerAxis = 16;  // a nice step for 5 lines gives at most 11
  for (int axis = 0; axis < 2 && step > 0; ++axis) {  // 0: meridians (constant lon), 1: parallels (constant lat)
    const double first = std::ceil(lon_lat_lo[axis] / step) * step;
    const double count = std::floor((lon_lat_hi[axis] + 1e-12 - first) / step) + 1;
    for (int line = 0; line < std::min(count, double{kMaxLinesPerAxis}); ++line) {
      const double value = first + line * step;
      nlohmann::json xy = nlohmann::json::array();
      for (int k = 0; k <= kTrace; ++k) {
        const int other = 1 - axis;
        Vec2d ll;
        ll[axis] = value;
        ll[other] = lon_lat_lo[other] + (lon_lat_hi[other] - lon_lat_lo[other]) * k / kTrace;
        const Vec2d local = frame.local_xy(ll, z);
        xy.push_back(local.x());
        xy.push_back(local.y());
      }
      lines.push_back({{"axis", axis == 0 ? "lon" : "lat"}, {"value", value},
                       {"label", degree_label(value, step, axis == 1)}, {"xy", std::move(xy)}});
    }
  }
  map["graticule"] = std::move(lines);

  // local ≈ A · (lon, lat, 1): least squares over the grid, relative to the area's centre lon/lat.
  const Vec2d centre = (lon_lat_lo + lon_lat_hi) / 2;
  Eigen::MatrixXd design(pairs.size(), 3);
  Eigen::MatrixXd target(pairs.size(), 2);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    design.row(k) << pairs[k].first.x() - centre.x(), pairs[k].first.y() - centre.y(), 1.0;
    target.row(k) = pairs[k].second.transpose();
  }
  const Eigen::MatrixXd affine = design.colPivHouseholderQr().solve(target);  // 3 × 2
  const double fit_error_m = (design * affine - target).rowwise().norm().maxCoeff();
  map["lon_lat_to_local"] = {{"centre", {centre.x(), centre.y()}},
                             {"x", {affine(0, 0), affine(1, 0), affine(2, 0)}},
                             {"y", {affine(0, 1), affine(1, 1), affine(2, 1)}},
                             {"max_error_m", fit_error_m}};
  if (!options.tile_url.empty()) {
    map["tile_url"] = options.tile_url;
    map["tile_attribution"] = options.tile_attribution;
  }
  return map;
}

nlohmann::json geofence_json(const nlohmann::json& summary, const std::filesystem::path& output_dir) {
  const auto file_pointer = "/config/airspace/geofence_file"_json_pointer;
  if (!summary.contains(file_pointer) || !summary[file_pointer].is_string()) return nullptr;
  const std::filesystem::path file = summary[file_pointer].get<std::string>();
  if (file.empty()) return nullptr;
  std::filesystem::path found;
  for (const auto& candidate : {file, output_dir / file}) {
    if (std::filesystem::is_regular_file(candidate)) {
      found = candidate;
      break;
    }
  }
  if (found.empty()) {
    spdlog::warn("report: the geofence file '{}' of the plan's config is not found (from the working directory or {}); "
                 "the map shows no geofence", file.string(), output_dir.string());
    return nullptr;
  }
  const nlohmann::json georeference =
      summary.value("/results/proxy/georeference"_json_pointer, nlohmann::json::object());
  const proxy::Geofence fence = proxy::read_geofence(found, georeference_of(georeference));
  return {{"file", found.string()}, {"include", polygons_json(fence.include)}, {"exclude", polygons_json(fence.exclude)}};
}

}  // namespace reconplan::report
