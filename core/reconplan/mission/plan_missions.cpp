#include "reconplan/mission/plan_missions.h"

#include <fstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "reconplan/mission/mission_formats.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

const ConfigNode& section_or_null(const ConfigNode& root, const char* name) {
  static const ConfigNode null_node;
  const ConfigNode* node = root.is_map() ? root.find(name) : nullptr;
  return node != nullptr ? *node : null_node;
}

class FileWriter {
 public:
  explicit FileWriter(std::filesystem::path root) : root_(std::move(root)) {}
  void write(const std::filesystem::path& relative, const std::string& text) {
    const auto path = root_ / relative;
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) throw Error("mission: cannot create directory " + path.parent_path().string() + ": " + ec.message());
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error("mission: cannot write " + path.string() + " (disk full or no permission?)");
    files.push_back(path);
  }
  std::vector<std::filesystem::path> files;

 private:
  std::filesystem::path root_;
};

}  // namespace

PlanMissionOptions PlanMissionOptions::from_config(const ConfigNode& root) {
  PlanMissionOptions o;
  o.trajectory = TrajectoryOptions::from_config(section_or_null(root, "trajectory"));
  o.flights = FlightOptions::from_config(section_or_null(root, "flights"));
  o.mission = MissionOptions::from_config(section_or_null(root, "mission"));
  return o;
}

nlohmann::json MissionSummary::to_json() const {
  nlohmann::json flights = nlohmann::json::array();
  for (const Flight& f : trajectory.flights) {
    flights.push_back({{"images", f.images}, {"distance_m", f.distance_m}, {"duration_s", f.duration_s},
                       {"routed_legs", f.routed_legs}, {"spline_rerouted_legs", f.spline_rerouted_legs},
                       {"polyline_legs", f.polyline_legs}});
  }
  nlohmann::json written = nlohmann::json::array();
  for (const auto& p : files) written.push_back(p.string());
  return {{"flights", std::move(flights)},
          {"num_flights", trajectory.flights.size()},
          {"images", trajectory.images},
          {"distance_m", trajectory.distance_m},
          {"duration_s", trajectory.duration_s},
          {"home", {trajectory.home.x(), trajectory.home.y(), trajectory.home.z()}},
          {"details", trajectory.details},
          {"files", std::move(written)},
          {"skipped_formats", skipped},
          {"georeference", georeference}};
}

std::unique_ptr<GeodeticFrame> resolve_geodetic_frame(const MissionOptions& mission, const proxy::Georeference* input_crs,
                                                      std::vector<std::string>& warnings) {
  if (input_crs != nullptr && input_crs->known()) {
    if (mission.geodetic_origin) {
      warnings.push_back("mission.geodetic_origin is ignored: the input is georeferenced (" + input_crs->crs_name +
                         "); positions come from its CRS");
    }
    try {
      return make_crs_frame(*input_crs, mission.vertical_datum);
    } catch (const InputError& e) {
      warnings.push_back(std::string("no latitude/longitude: ") + e.what());
      return nullptr;
    }
  }
  if (mission.geodetic_origin) return make_tangent_plane_frame(*mission.geodetic_origin, mission.vertical_datum);
  return nullptr;
}

MissionSummary write_missions(const std::vector<ViewPose>& views, const Trajectory& trajectory, const Camera& camera,
                              const MissionOptions& mission, const FlightOptions& flights,
                              const std::optional<Box3d>& geofence, const std::filesystem::path& out_dir,
                              const proxy::Georeference* input_crs) {
  mission.check();
  std::vector<std::string> warnings;
  const std::unique_ptr<GeodeticFrame> frame = resolve_geodetic_frame(mission, input_crs, warnings);
  return write_missions(views, trajectory, camera, mission, flights, geofence, out_dir, frame.get(), std::move(warnings));
}

MissionSummary write_missions(const std::vector<ViewPose>& views, const Trajectory& trajectory, const Camera& camera,
                              const MissionOptions& mission, const FlightOptions& flights,
                              const std::optional<Box3d>& geofence, const std::filesystem::path& out_dir,
                              const GeodeticFrame* frame, std::vector<std::string> warnings) {
  mission.check();
  MissionSummary summary;
  summary.trajectory = trajectory;
  if (frame) {
    for (const auto& w : frame->warnings()) warnings.push_back(w);
    summary.georeference = frame->to_json();
  }
  // Every file gets what is flown: pitches within the camera's gimbal range, a hold at every view.
  Trajectory flown = trajectory;
  std::size_t clamped = conform_to_flight_options(flown, flights);
  std::vector<ViewPose> flown_views = views;
  for (ViewPose& v : flown_views) {
    const double inside = flights.gimbal.clamp_pitch(v.pitch_deg);
    clamped += inside != v.pitch_deg ? 1 : 0;
    v.pitch_deg = inside;
  }
  if (clamped > 0) {
    warnings.push_back(fmt::format("{} pitches outside the gimbal's range [{}, {}] deg were clamped to it (camera "
                                   "min_gimbal_pitch_deg / max_gimbal_pitch_deg; engine.max_pitch_deg limits the "
                                   "planned views)",
                                   clamped, flights.gimbal.min_pitch_deg, flights.gimbal.max_pitch_deg));
  }
  for (const auto& w : warnings) spdlog::warn("mission: {}", w);
  const MissionContext ctx{flown_views, flown, camera, frame, geofence, flights.vehicle.horizontal_speed_mps,
                           flights.waypoint_hold_s, flights.acceptance_radius_m, flights.vehicle.yaw_rate_deg_s,
                           flights.gimbal};
  FileWriter out(out_dir);
  const std::string georeference_text = frame ? summary.georeference.dump(1) + "\n" : std::string();
  if (frame) out.write("georeference.json", georeference_text);
  for (const std::string& format : mission.formats) {
    if (MissionOptions::needs_geodetic(format) && !frame) {
      summary.skipped.push_back(format +
                                ": needs latitude/longitude: a georeferenced input (CityJSON referenceSystem, GeoTIFF "
                                "CRS, or proxy.crs for PLY/OBJ/OFF and point clouds) or mission.geodetic_origin "
                                "{lat, lon, h}");
      continue;
    }
    if (format == "geojson" && !frame->has_ellipsoidal_heights()) {
      summary.skipped.push_back("geojson: needs WGS 84 ellipsoidal heights (RFC 7946): " + frame->ellipsoidal_unavailable());
      continue;
    }
    if (format == "views_csv") {
      out.write("views.csv", views_csv(ctx));
    } else if (format == "views_json") {
      out.write("views.json", views_json(ctx).dump(1) + "\n");
    } else if (format == "trajectory_csv") {
      out.write("trajectory.csv", trajectory_csv(ctx));
    } else if (format == "trajectory_json") {
      out.write("trajectory.json", trajectory_json(ctx).dump(1) + "\n");
    } else if (format == "colmap") {
      out.write("colmap/cameras.txt", colmap_cameras_txt(camera));
      out.write("colmap/images.txt", colmap_images_txt(ctx, mission.colmap_image_extension));
      out.write("colmap/points3D.txt", colmap_points3d_txt());
      if (frame) out.write("colmap/georeference.json", georeference_text);
    } else if (format == "qgc") {
      for (std::size_t f = 0; f < trajectory.flights.size(); ++f) {
        for (const std::string& flavour : mission.flavours) {
          const QgcFlavour which = flavour == "ardupilot" ? QgcFlavour::ArduPilot : QgcFlavour::Px4;
          out.write(fmt::format("qgc/flight_{:02d}.{}.plan", f + 1, flavour), qgc_plan(ctx, f, which).dump(2) + "\n");
        }
      }
    } else if (format == "kml") {
      out.write("mission.kml", kml_document(ctx));
    } else if (format == "geojson") {
      out.write("mission.geojson", geojson_document(ctx).dump(1) + "\n");
    } else if (format == "litchi") {
      for (std::size_t f = 0; f < trajectory.flights.size(); ++f) {
        const auto parts = litchi_csv(ctx, f);
        for (std::size_t p = 0; p < parts.size(); ++p) {
          out.write(parts.size() == 1 ? fmt::format("litchi/flight_{:02d}.csv", f + 1)
                                      : fmt::format("litchi/flight_{:02d}_part{}.csv", f + 1, p + 1),
                    parts[p]);
        }
      }
    }
  }
  for (const auto& s : summary.skipped) spdlog::warn("mission: skipped {}", s);
  summary.files = std::move(out.files);
  spdlog::info("mission: wrote {} files to {}", summary.files.size(), out_dir.string());
  return summary;
}

MissionSummary plan_missions(const std::vector<ViewPose>& views, const TourResult& tour, const Airspace* airspace,
                             const Camera& camera, const PlanMissionOptions& options,
                             const std::filesystem::path& out_dir, const proxy::Georeference* input_crs) {
  if (views.empty()) throw InputError("mission: no views to plan flights for");
  if (tour.legs.empty() || tour.legs.front().empty()) throw InputError("mission: the tour has no legs (was it solved?)");
  options.mission.check();
  const Vec3d home = tour.legs.front().front();
  const Trajectory trajectory = plan_trajectory(views, tour, airspace, home, options.trajectory, options.flights);
  std::optional<Box3d> geofence;
  if (airspace != nullptr) geofence = airspace->bounds();
  return write_missions(views, trajectory, camera, options.mission, options.flights, geofence, out_dir, input_crs);
}

}  // namespace reconplan
