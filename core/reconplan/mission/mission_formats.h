#pragma once
// The mission file formats, each a pure function from the plan to the file's text (written by
// plan_missions / write_missions, and parsed back field by field in tests/mission).
//
// Positions go through ctx.geodetic (geodetic.h): WGS 84 latitude/longitude, exact. Heights
// (docs/conventions.md): QGroundControl (frame 3, MAV_FRAME_GLOBAL_RELATIVE_ALT) and Litchi
// (altitude mode 0) use metres above the take-off point (orthometric height − that of the home
// ground), QGC's plannedHomePosition and KML (altitudeMode absolute) orthometric heights (above
// sea level), GeoJSON ellipsoidal heights (RFC 7946). Headings are true bearings at each point.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"
#include "reconplan/mission/geodetic.h"
#include "reconplan/trajectory/trajectory.h"

namespace reconplan {

struct MissionContext {
  const std::vector<ViewPose>& views;
  const Trajectory& trajectory;
  Camera camera;
  const GeodeticFrame* geodetic = nullptr;  ///< null: local coordinates only
  std::optional<Box3d> geofence{};          ///< the airspace bounds (ENU), if known
  double max_speed_mps = 5.0;
  double hold_s = 0.0;                      ///< flights.waypoint_hold_s (settle time), for the record
  double acceptance_radius_m = 0.5;         ///< on every NAV_WAYPOINT
  double yaw_rate_deg_s = 60.0;             ///< ArduPilot's CONDITION_YAW rate
  Gimbal gimbal{};                          ///< pitches are written within its range
};

enum class QgcFlavour { Px4, ArduPilot };

// MAVLink numbers used in the plans.
namespace mav {
inline constexpr int kCmdNavWaypoint = 16;
inline constexpr int kCmdNavLand = 21;
inline constexpr int kCmdNavTakeoff = 22;
inline constexpr int kCmdConditionDelay = 112;
inline constexpr int kCmdConditionYaw = 115;
inline constexpr int kCmdDoChangeSpeed = 178;
inline constexpr int kCmdDoMountControl = 205;
inline constexpr int kCmdSetCameraMode = 530;
inline constexpr int kCmdDoGimbalManagerPitchYaw = 1000;
inline constexpr int kCmdImageStartCapture = 2000;
inline constexpr int kSpeedTypeGround = 1;  ///< DO_CHANGE_SPEED param1
inline constexpr int kCameraModeImage = 0;  ///< SET_CAMERA_MODE param2
inline constexpr int kFrameMission = 2;
inline constexpr int kFrameGlobalRelativeAlt = 3;
inline constexpr int kAutopilotArduPilot = 3;
inline constexpr int kAutopilotPx4 = 12;
inline constexpr int kTypeQuadrotor = 2;
inline constexpr int kMountModeMavlinkTargeting = 2;
}  // namespace mav

// Local outputs (latitude, longitude, ellipsoidal and orthometric height and true heading columns
// added when ctx.geodetic is set; the ellipsoidal height is empty/null where it is unavailable).
std::string views_csv(const MissionContext& ctx);
nlohmann::json views_json(const MissionContext& ctx);
std::string trajectory_csv(const MissionContext& ctx);
nlohmann::json trajectory_json(const MissionContext& ctx);
std::string colmap_cameras_txt(const Camera& camera);
/// `image_extension` names the photo files view_NNNNN<extension> (NNNNN: index in ctx.views):
/// ".jpg" for a drone's photos, ".png" for the benchmark's rendered images.
std::string colmap_images_txt(const MissionContext& ctx, std::string_view image_extension = ".jpg");
std::string colmap_points3d_txt();

// Geodetic outputs: throw Error if ctx.geodetic is null (callers skip them instead); GeoJSON also
// if the frame has no ellipsoidal heights (a missing geoid grid).
/// One flight as a QGroundControl plan. Item order (docs/conventions.md, "Mission command
/// sequencing and timing"): DO_CHANGE_SPEED and SET_CAMERA_MODE (image) after TAKEOFF on PX4,
/// before it on ArduPilot; then per waypoint
///   PX4:       [view: GIMBAL_MANAGER_PITCHYAW] NAV_WAYPOINT(hold, radius, yaw) [view: IMAGE_START_CAPTURE]
///   ArduPilot: CONDITION_YAW NAV_WAYPOINT(radius) [view: MOUNT_CONTROL CONDITION_YAW CONDITION_DELAY
///              IMAGE_START_CAPTURE NAV_WAYPOINT(same place, hold)]
/// and LAND: the photo runs while the vehicle holds still at the view, heading and gimbal set.
nlohmann::json qgc_plan(const MissionContext& ctx, std::size_t flight, QgcFlavour flavour);
std::string kml_document(const MissionContext& ctx);
nlohmann::json geojson_document(const MissionContext& ctx);
/// Litchi missions hold at most 99 waypoints: one CSV per part of the flight.
inline constexpr std::size_t kLitchiMaxWaypoints = 99;
std::vector<std::string> litchi_csv(const MissionContext& ctx, std::size_t flight);
const std::vector<std::string>& litchi_header();

}  // namespace reconplan
