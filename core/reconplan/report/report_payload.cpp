#include "reconplan/report/report_payload.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "reconplan/planning/evaluation_report.h"
#include "reconplan/report/display_decimation.h"
#include "reconplan/report/geo_frame.h"
#include "reconplan/report/map_layer.h"
#include "reconplan/util/error.h"
#include "reconplan/version.h"

namespace reconplan::report {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::uint16_t kNoFlight = 0xffff;

template <typename T>
TypedBuffer typed_buffer(std::string name, std::string type, const std::vector<T>& values) {
  TypedBuffer b{std::move(name), std::move(type), std::vector<std::byte>(values.size() * sizeof(T))};
  if (!values.empty()) std::memcpy(b.bytes.data(), values.data(), b.bytes.size());
  return b;
}

void push_relative(std::vector<float>& out, const Vec3d& p, const Vec3d& origin) {
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(p[k] - origin[k]));
}

std::uint8_t quantize_h(float h) {
  const float t = std::isfinite(h) ? std::clamp(h / kReportHClamp, 0.0f, 1.0f) : 0.0f;
  return static_cast<std::uint8_t>(std::lround(t * 255.0f));
}

/// The colour of each uint8 level: the same map as samples.ply (reconstructability_color).
nlohmann::json colormap_json() {
  nlohmann::json rgb = nlohmann::json::array();
  for (int q = 0; q < 256; ++q) {
    const auto c = reconstructability_color(static_cast<float>(q) / 255.0f * kReportHClamp, kReportHClamp);
    rgb.push_back(c[0]);
    rgb.push_back(c[1]);
    rgb.push_back(c[2]);
  }
  return {{"h_clamp", kReportHClamp}, {"rgb", std::move(rgb)}};
}

Box3d bounds_of(const PlanOutputs& o) {
  Box3d box;
  for (const Vec3f& v : o.mesh.vertices) box.extend(v.cast<double>());
  for (const ViewPose& v : o.views) box.extend(v.position);
  if (o.trajectory) box.extend(o.trajectory->home);
  if (box.isEmpty()) box.extend(Vec3d::Zero());
  return box;
}

void add_mesh(const PlanOutputs& o, const ReportOptions& options, const Vec3d& origin, ReportPayload& p) {
  const TriangleMesh shown = decimate_for_display(o.mesh, options.max_display_triangles);
  std::vector<float> positions;
  positions.reserve(shown.vertices.size() * 3);
  for (const Vec3f& v : shown.vertices) push_relative(positions, v.cast<double>(), origin);
  std::vector<std::uint32_t> indices;
  indices.reserve(shown.triangles.size() * 3);
  for (const Vec3i& t : shown.triangles) {
    for (int k = 0; k < 3; ++k) indices.push_back(static_cast<std::uint32_t>(t[k]));
  }
  p.buffers.push_back(typed_buffer("mesh_positions", "f32", positions));
  p.buffers.push_back(typed_buffer("mesh_indices", "u32", indices));
  const bool colored = shown.vertex_colors.size() == shown.vertices.size() && !shown.vertices.empty();
  if (colored) {
    std::vector<std::uint8_t> rgb;
    rgb.reserve(shown.vertices.size() * 3);
    for (const auto& c : shown.vertex_colors) rgb.insert(rgb.end(), {c[0], c[1], c[2]});
    p.buffers.push_back(typed_buffer("mesh_colors", "u8", rgb));
  }
  p.meta["mesh"] = {{"file", o.mesh_file}, {"triangles", o.mesh.num_triangles()},
                    {"display_triangles", shown.num_triangles()}, {"colored", colored}};
}

void add_samples(const PlanOutputs& o, const ReportOptions& options, const Vec3d& origin, ReportPayload& p) {
  const PointCloud* reference = o.samples ? &*o.samples : o.initial_samples ? &*o.initial_samples : nullptr;
  if (!reference) {
    p.meta["samples"] = {{"count", 0}, {"display_count", 0}};
    return;
  }
  const std::vector<std::uint32_t> shown = strided_indices(reference->positions.size(), options.max_display_samples);
  std::vector<float> positions;
  std::vector<std::int8_t> normals;
  positions.reserve(shown.size() * 3);
  const bool with_normals = reference->normals.size() == reference->positions.size();
  for (std::uint32_t i : shown) {
    push_relative(positions, reference->positions[i].cast<double>(), origin);
    if (with_normals) {
      for (int k = 0; k < 3; ++k) normals.push_back(static_cast<std::int8_t>(std::lround(reference->normals[i][k] * 127.0f)));
    }
  }
  p.buffers.push_back(typed_buffer("sample_positions", "f32", positions));
  if (with_normals) p.buffers.push_back(typed_buffer("sample_normals", "i8", normals));
  nlohmann::json sets = nlohmann::json::array();
  auto add_h = [&](const std::optional<PointCloud>& cloud, const char* name, const char* label) {
    if (!cloud || cloud->values.size() != cloud->positions.size()) return;
    std::vector<std::uint8_t> h;
    h.reserve(shown.size());
    for (std::uint32_t i : shown) h.push_back(quantize_h(cloud->values[i]));
    p.buffers.push_back(typed_buffer(std::string("h_") + name, "u8", h));
    sets.push_back({{"name", name}, {"label", label}});
  };
  add_h(o.initial_samples, "initial", "initial network");
  // samples.ply without initial_samples.ply: the output of `reconplan evaluate`.
  add_h(o.samples, "optimized", o.initial_samples ? "optimized views" : "evaluated views");
  p.meta["samples"] = {{"count", reference->positions.size()}, {"display_count", shown.size()},
                       {"normals", with_normals}, {"h_sets", std::move(sets)}};
}

void add_views_and_flights(const PlanOutputs& o, const ReportOptions& options, const Vec3d& origin, ReportPayload& p) {
  std::vector<float> poses;
  poses.reserve(o.views.size() * 5);
  for (const ViewPose& v : o.views) {
    push_relative(poses, v.position, origin);
    // Any finite yaw is a valid heading (a view file may say 7200°): folded into (-180, 180] so
    // that the float keeps it (a double beyond the float range would be undefined behaviour).
    poses.push_back(static_cast<float>(std::remainder(v.yaw_deg, 360.0)));
    poses.push_back(static_cast<float>(v.pitch_deg));
  }
  std::vector<std::uint16_t> view_flight(o.views.size(), kNoFlight);
  std::vector<std::uint32_t> view_order(o.views.size(), 0);  // position of the view in its flight
  nlohmann::json flights = nlohmann::json::array();
  std::vector<float> path;
  if (o.trajectory) {
    std::size_t total_points = 0;
    for (const Flight& f : o.trajectory->flights) total_points += f.samples.size();
    for (std::size_t fi = 0; fi < o.trajectory->flights.size(); ++fi) {
      const Flight& f = o.trajectory->flights[fi];
      for (std::size_t k = 0; k < f.views.size(); ++k) {
        if (f.views[k] < view_flight.size()) {
          view_flight[f.views[k]] = static_cast<std::uint16_t>(std::min<std::size_t>(fi, kNoFlight - 1));
          view_order[f.views[k]] = static_cast<std::uint32_t>(k);
        }
      }
      // This flight's share of the display budget; its first and last points always stay.
      const std::size_t budget = std::max<std::size_t>(
          2, options.max_display_path_points * f.samples.size() / std::max<std::size_t>(1, total_points));
      const std::size_t offset = path.size() / 3;
      double takeoff_z = f.samples.empty() ? 0.0 : f.samples.front().position.z(), max_z = takeoff_z;
      for (const PathSample& s : f.samples) max_z = std::max(max_z, s.position.z());
      std::vector<std::uint32_t> kept = strided_indices(f.samples.size(), budget);
      if (!f.samples.empty() && kept.back() != f.samples.size() - 1) kept.push_back(static_cast<std::uint32_t>(f.samples.size() - 1));
      for (std::uint32_t i : kept) push_relative(path, f.samples[i].position, origin);
      nlohmann::json jf{{"index", fi + 1}, {"views", f.views.size()}, {"images", f.images},
                        {"duration_s", f.duration_s}, {"distance_m", f.distance_m},
                        {"max_height_above_takeoff_m", max_z - takeoff_z}, {"routed_legs", f.routed_legs},
                        {"path_offset", offset}, {"path_count", kept.size()}};
      if (!f.samples.empty()) {
        const Vec3d& a = f.samples.front().position;
        const Vec3d& b = f.samples.back().position;
        jf["takeoff"] = {a.x(), a.y(), a.z()};
        jf["landing"] = {b.x(), b.y(), b.z()};
      }
      flights.push_back(std::move(jf));
    }
    const Vec3d& home = o.trajectory->home;
    p.meta["home"] = {home.x(), home.y(), home.z()};
    p.meta["trajectory_totals"] = {{"distance_m", o.trajectory->distance_m}, {"duration_s", o.trajectory->duration_s},
                                   {"images", o.trajectory->images}};
  }
  p.buffers.push_back(typed_buffer("view_poses", "f32", poses));
  p.buffers.push_back(typed_buffer("view_flight", "u16", view_flight));
  p.buffers.push_back(typed_buffer("view_order", "u32", view_order));
  p.buffers.push_back(typed_buffer("path_positions", "f32", path));
  p.meta["views"] = {{"count", o.views.size()}};
  p.meta["flights"] = std::move(flights);
}

}  // namespace

ReportPayload build_report_payload(const PlanOutputs& o, const ReportOptions& options) {
  ReportPayload p;
  const Box3d bounds = bounds_of(o);
  // Display origin: the centre of everything, in whole metres, so float32 keeps millimetres.
  const Vec3d origin = bounds.center().array().round().matrix();
  p.meta["reconplan_version"] = kVersion;
  p.meta["output_dir"] = o.dir.string();
  p.meta["summary"] = o.summary;
  p.meta["config_yaml"] = o.config_yaml;
  p.meta["origin"] = {origin.x(), origin.y(), origin.z()};
  p.meta["bounds"] = {bounds.min().x(), bounds.min().y(), bounds.min().z(),
                      bounds.max().x(), bounds.max().y(), bounds.max().z()};
  p.meta["camera"] = {{"name", o.camera.name},
                      {"horizontal_fov_deg", o.camera.horizontal_fov_rad() * kRadToDeg},
                      {"vertical_fov_deg", o.camera.vertical_fov_rad() * kRadToDeg},
                      {"max_view_distance_m", o.max_view_distance_m},
                      {"max_observation_angle_deg", o.max_observation_angle_deg}};
  p.meta["colormap"] = colormap_json();
  add_mesh(o, options, origin, p);
  add_samples(o, options, origin, p);
  add_views_and_flights(o, options, origin, p);

  nlohmann::json plots = nlohmann::json::array();
  for (const SvgPlot& plot : o.plots) plots.push_back({{"file", plot.file}, {"svg", plot.svg}});
  p.meta["plots"] = std::move(plots);
  // The geofence and the map come from summary.json's config and georeference: a value of an
  // unexpected type there (an edited or foreign file) is an input error naming it.
  try {
    p.meta["geofence"] = geofence_json(o.summary, o.dir);
    if (const auto frame = geo_frame_of_summary(o.summary)) {
      const double margin = 0.1 * std::max(1.0, (bounds.max() - bounds.min()).head<2>().maxCoeff());
      p.meta["map"] = map_layer_json(*frame, bounds.min().head<2>() - Vec2d::Constant(margin),
                                     bounds.max().head<2>() + Vec2d::Constant(margin), bounds.min().z(), options.map);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + (o.dir / "summary.json").string() + "': unexpected content (" + e.what() +
                     "); re-run `reconplan plan` to write a fresh one");
  } catch (const ConfigError& e) {  // e.g. a geodetic origin out of range: its check names the config key
    throw InputError("'" + (o.dir / "summary.json").string() + "': a value the plan cannot have written (" +
                     e.what() + "); re-run `reconplan plan` to write a fresh one");
  }
  p.meta["buffers"] = nlohmann::json::array();
  for (const TypedBuffer& b : p.buffers) p.meta["buffers"].push_back({{"name", b.name}, {"type", b.type}});
  return p;
}

}  // namespace reconplan::report
