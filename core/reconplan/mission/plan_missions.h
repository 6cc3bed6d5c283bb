#pragma once
// The entry points of the trajectory and mission stages, for the pipeline and `reconplan export`.
//
//   PlanMissionOptions options = PlanMissionOptions::from_config(root);   // trajectory, flights, mission
//   Vec3d home = resolve_home(options.flights, airspace);                  // before the tour: TourProblem.home
//   ... tour solver ...
//   MissionSummary summary = plan_missions(views, tour_result, airspace, camera, options, out_dir);
//
// Files written under out_dir (by format): views.csv, views.json, trajectory.csv, trajectory.json,
// qgc/flight_NN.<px4|ardupilot>.plan, mission.kml, mission.geojson, litchi/flight_NN[_partK].csv,
// colmap/{cameras,images,points3D}.txt, and where the plan is on Earth georeference.json (and
// colmap/georeference.json): CRS, origin (local, CRS, WGS 84), datums, transformation.
//
// Where the frame comes from (resolve_geodetic_frame): the input's CRS (proxy Georeference) if it
// has one, else mission.geodetic_origin, else none (the lat/lon formats are skipped with a warning).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/camera/camera.h"
#include "reconplan/mission/mission_options.h"
#include "reconplan/proxy/georeference.h"
#include "reconplan/trajectory/home.h"
#include "reconplan/trajectory/trajectory.h"

namespace reconplan {

struct PlanMissionOptions {
  TrajectoryOptions trajectory;
  FlightOptions flights;
  MissionOptions mission;

  /// Binds the sections `trajectory`, `flights` and `mission` of the root config (each optional).
  static PlanMissionOptions from_config(const ConfigNode& root);
};

struct MissionSummary {
  Trajectory trajectory;
  std::vector<std::filesystem::path> files;  ///< written, in order
  std::vector<std::string> skipped;          ///< "format: reason"
  nlohmann::json georeference;               ///< GeodeticFrame::to_json(), null without a frame
  /// For summary.json: flights (distance, images, duration), totals, rerouting counts, files.
  nlohmann::json to_json() const;
};

/// The geodetic frame of a plan: the input's CRS (`input_crs`, if known; a geodetic_origin given
/// as well is ignored with a warning), else mission.geodetic_origin, else null. Appends to
/// `warnings` what the user should know, including why lat/lon formats cannot be written.
/// Throws ConfigError for a bad origin or vertical datum.
std::unique_ptr<GeodeticFrame> resolve_geodetic_frame(const MissionOptions& mission, const proxy::Georeference* input_crs,
                                                      std::vector<std::string>& warnings);

/// The trajectory (plan_trajectory with home = tour.legs[0][0]) and every configured mission
/// format. Throws like plan_trajectory, and Error if a file cannot be written.
MissionSummary plan_missions(const std::vector<ViewPose>& views, const TourResult& tour, const Airspace* airspace,
                             const Camera& camera, const PlanMissionOptions& options,
                             const std::filesystem::path& out_dir, const proxy::Georeference* input_crs = nullptr);

/// Writes the configured formats of a finished trajectory (used by plan_missions and export).
/// `geofence`: the airspace bounds, if known; `input_crs`: the georeference of the input, if any.
MissionSummary write_missions(const std::vector<ViewPose>& views, const Trajectory& trajectory, const Camera& camera,
                              const MissionOptions& mission, const FlightOptions& flights,
                              const std::optional<Box3d>& geofence, const std::filesystem::path& out_dir,
                              const proxy::Georeference* input_crs = nullptr);
/// The same with the frame given (null: local formats only), e.g. rebuilt from georeference.json.
MissionSummary write_missions(const std::vector<ViewPose>& views, const Trajectory& trajectory, const Camera& camera,
                              const MissionOptions& mission, const FlightOptions& flights,
                              const std::optional<Box3d>& geofence, const std::filesystem::path& out_dir,
                              const GeodeticFrame* frame, std::vector<std::string> warnings);

}  // namespace reconplan
