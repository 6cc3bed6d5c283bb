// Geodetic outputs: QGroundControl plans (PX4, ArduPilot), KML, GeoJSON, Litchi CSV.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reconplan/mission/mission_formats.h"
#include "reconplan/trajectory/flights.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

const GeodeticFrame& require_geodetic(const MissionContext& ctx, const char* format) {
  if (ctx.geodetic == nullptr) {
    throw Error(std::string(format) + " needs a georeferenced input or mission.geodetic_origin; a programming error: "
                "callers skip geodetic formats without one");
  }
  return *ctx.geodetic;
}

const Flight& flight_at(const MissionContext& ctx, std::size_t flight) {
  if (flight >= ctx.trajectory.flights.size()) {
    throw Error(fmt::format("mission: flight {} does not exist (the plan has {})", flight + 1, ctx.trajectory.flights.size()));
  }
  return ctx.trajectory.flights[flight];
}

// Height above the take-off point, as the autopilots and Litchi count it: the difference of the
// orthometric heights (exact whatever the frame; z differences are not, e.g. on a tangent plane).
double relative_altitude(const MissionContext& ctx, const Vec3d& p) {
  const Vec3d& home = ctx.trajectory.home;
  return ctx.geodetic->orthometric_height(p) -
         ctx.geodetic->orthometric_height(Vec3d(home.x(), home.y(), ctx.trajectory.home_ground_z));
}

// Heading for the autopilots: the true bearing at the point, [0, 360).
double heading(const MissionContext& ctx, const Vec3d& p, double yaw_deg) {
  return ctx.geodetic->true_heading_deg(p, yaw_deg);
}

nlohmann::json item(int& sequence, int command, int frame, const std::vector<nlohmann::json>& params,
                    std::optional<double> altitude = std::nullopt) {
  nlohmann::json j{{"type", "SimpleItem"}, {"autoContinue", true}, {"command", command},
                   {"doJumpId", ++sequence}, {"frame", frame},     {"params", params}};
  if (altitude) {
    j["Altitude"] = *altitude;
    j["AltitudeMode"] = 1;  // relative to home
    j["AMSLAltAboveTerrain"] = nullptr;
  }
  return j;
}

const nlohmann::json kNull = nullptr;

}  // namespace

nlohmann::json qgc_plan(const MissionContext& ctx, std::size_t flight_index, QgcFlavour flavour) {
  const GeodeticFrame& geo = require_geodetic(ctx, "the QGroundControl plan");
  const Flight& flight = flight_at(ctx, flight_index);
  const bool px4 = flavour == QgcFlavour::Px4;
  nlohmann::json items = nlohmann::json::array();
  int seq = 0;

  const Vec3d home = ctx.trajectory.home;
  const Geodetic home_geo = geo.to_geodetic(home);
  // Take off to the altitude of the first waypoint after home (the top of the vertical climb).
  const Vec3d first_air = flight.waypoints.size() > 1 ? flight.waypoints[1].position : home;
  // The cruise speed for both autopilots (the plan's cruiseSpeed only feeds QGC's estimate) and the
  // camera in photo mode before the first capture. PX4 runs them after the take-off; ArduPilot
  // would drop them there (they would run during the first waypoint, which the take-off already
  // reached), so it gets them first: they run during the take-off.
  auto setup = [&] {
    items.push_back(item(seq, mav::kCmdDoChangeSpeed, mav::kFrameMission,
                         {mav::kSpeedTypeGround, ctx.max_speed_mps, -1, 0, 0, 0, 0}));
    items.push_back(item(seq, mav::kCmdSetCameraMode, mav::kFrameMission,
                         {0, mav::kCameraModeImage, kNull, kNull, kNull, kNull, kNull}));
  };
  if (!px4) setup();
  items.push_back(item(seq, mav::kCmdNavTakeoff, mav::kFrameGlobalRelativeAlt,
                       {0, 0, 0, kNull, home_geo.latitude_deg, home_geo.longitude_deg, relative_altitude(ctx, first_air)},
                       relative_altitude(ctx, first_air)));
  if (px4) setup();
  for (std::size_t i = 1; i + 1 < flight.waypoints.size(); ++i) {
    const Waypoint& w = flight.waypoints[i];
    const Geodetic g = geo.to_geodetic(w.position);
    const double alt = relative_altitude(ctx, w.position);
    const bool view = w.kind == WaypointKind::View;
    const double pitch = ctx.gimbal.clamp_pitch(w.pitch_deg);
    auto nav = [&](double hold_s) {
      // PX4 turns the vehicle to param 4 on the way; ArduPilot ignores it (CONDITION_YAW instead).
      const nlohmann::json yaw = px4 ? nlohmann::json(heading(ctx, w.position, w.yaw_deg)) : kNull;
      items.push_back(item(seq, mav::kCmdNavWaypoint, mav::kFrameGlobalRelativeAlt,
                           {hold_s, ctx.acceptance_radius_m, 0, yaw, g.latitude_deg, g.longitude_deg, alt}, alt));
    };
    // Absolute heading at the yaw rate, shortest direction.
    auto condition_yaw = [&] {
      items.push_back(item(seq, mav::kCmdConditionYaw, mav::kFrameMission,
                           {heading(ctx, w.position, w.yaw_deg), ctx.yaw_rate_deg_s, 0, 0, 0, 0, 0}));
    };
    // One image: id 0 (all cameras), interval 0, total 1, sequence number = view index + 1.
    auto capture = [&] {
      items.push_back(item(seq, mav::kCmdImageStartCapture, mav::kFrameMission,
                           {0, 0, 1, static_cast<double>(w.view + 1), kNull, kNull, kNull}));
    };
    if (px4) {
      // PX4 runs items one after another: the gimbal tilts on the way to the view, the waypoint
      // is done once reached (and its heading), after its hold; the capture follows at the view.
      if (view) {
        items.push_back(item(seq, mav::kCmdDoGimbalManagerPitchYaw, mav::kFrameMission,
                             {pitch, 0.0, kNull, kNull, 0, 0, 0}));
      }
      nav(view ? w.hold_s : 0.0);
      if (view) capture();
      continue;
    }
    // ArduPilot (AP_Mission) starts the DO items after a NAV command together with the next NAV
    // command and drops those not done when that one completes. A CONDITION_YAW before each
    // waypoint turns the vehicle on the way there (WP_YAW_BEHAVIOR would face the travel direction).
    // At a view the vehicle stops; the orientation items and the capture run during a second
    // waypoint at the same place whose hold outlasts them: the gimbal starts, the heading is
    // awaited, the delay covers the tilt and the settle time, then the photo.
    condition_yaw();
    nav(0.0);
    if (!view) continue;
    items.push_back(item(seq, mav::kCmdDoMountControl, mav::kFrameMission,
                         {pitch, 0.0, 0.0, 0, 0, 0, mav::kMountModeMavlinkTargeting}));
    condition_yaw();
    items.push_back(item(seq, mav::kCmdConditionDelay, mav::kFrameMission,
                         {std::max(0.0, w.hold_s - w.turn_s - kCommandMarginS), 0, 0, 0, 0, 0, 0}));
    capture();
    nav(w.hold_s);
  }
  items.push_back(item(seq, mav::kCmdNavLand, mav::kFrameGlobalRelativeAlt,
                       {0, 0, 0, kNull, home_geo.latitude_deg, home_geo.longitude_deg, 0.0}, 0.0));

  const Vec3d ground_point(home.x(), home.y(), ctx.trajectory.home_ground_z);
  const Geodetic ground = geo.to_geodetic(ground_point);
  const double ground_amsl = geo.orthometric_height(ground_point);  // QGC: AMSL
  nlohmann::json polygons = nlohmann::json::array();
  if (ctx.geofence) {
    nlohmann::json polygon = nlohmann::json::array();
    const Box3d& b = *ctx.geofence;
    for (const Vec2d& c : {Vec2d(b.min().x(), b.min().y()), Vec2d(b.max().x(), b.min().y()),
                           Vec2d(b.max().x(), b.max().y()), Vec2d(b.min().x(), b.max().y())}) {
      const Geodetic g = geo.to_geodetic(Vec3d(c.x(), c.y(), 0.0));
      polygon.push_back({g.latitude_deg, g.longitude_deg});
    }
    polygons.push_back({{"inclusion", true}, {"polygon", std::move(polygon)}, {"version", 1}});
  }
  return {{"fileType", "Plan"},
          {"version", 1},
          {"groundStation", "QGroundControl"},
          {"mission",
           {{"version", 2},
            {"firmwareType", px4 ? mav::kAutopilotPx4 : mav::kAutopilotArduPilot},
            {"vehicleType", mav::kTypeQuadrotor},
            {"cruiseSpeed", ctx.max_speed_mps},
            {"hoverSpeed", ctx.max_speed_mps},
            {"globalPlanAltitudeMode", 1},
            {"plannedHomePosition", {ground.latitude_deg, ground.longitude_deg, ground_amsl}},
            {"items", std::move(items)}}},
          {"geoFence", {{"version", 2}, {"circles", nlohmann::json::array()}, {"polygons", std::move(polygons)}}},
          {"rallyPoints", {{"version", 2}, {"points", nlohmann::json::array()}}}};
}

std::string kml_document(const MissionContext& ctx) {
  const GeodeticFrame& geo = require_geodetic(ctx, "KML");
  // altitudeMode absolute: metres above sea level, i.e. orthometric heights.
  auto coordinates = [&](const Vec3d& p) {
    const Geodetic g = geo.to_geodetic(p);
    return fmt::format("{:.9f},{:.9f},{:.3f}", g.longitude_deg, g.latitude_deg, geo.orthometric_height(p));
  };
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n<name>reconplan mission</name>\n" +
      fmt::format("<description>heights above sea level: {}</description>\n", geo.orthometric_datum());
  for (std::size_t f = 0; f < ctx.trajectory.flights.size(); ++f) {
    const Flight& flight = ctx.trajectory.flights[f];
    out += fmt::format("<Placemark>\n<name>flight {}</name>\n<description>{} images, {:.0f} m, {:.1f} min</description>\n",
                       f + 1, flight.images, flight.distance_m, flight.duration_s / 60.0);
    out += "<LineString>\n<altitudeMode>absolute</altitudeMode>\n<coordinates>";
    for (std::size_t i = 0; i < flight.waypoints.size(); ++i) {
      if (i > 0) out += ' ';
      out += coordinates(flight.waypoints[i].position);
    }
    out += "</coordinates>\n</LineString>\n</Placemark>\n";
  }
  out += "<Folder>\n<name>cameras</name>\n";
  for (std::size_t f = 0; f < ctx.trajectory.flights.size(); ++f) {
    for (auto v : ctx.trajectory.flights[f].views) {
      const ViewPose& view = ctx.views.at(v);
      out += fmt::format(
          "<Placemark>\n<name>view {}</name>\n<description>flight {}, yaw {:.1f} deg, pitch {:.1f} deg</description>\n"
          "<Point>\n<altitudeMode>absolute</altitudeMode>\n<coordinates>{}</coordinates>\n</Point>\n</Placemark>\n",
          v, f + 1, geo.true_heading_deg(view.position, view.yaw_deg), view.pitch_deg, coordinates(view.position));
    }
  }
  out += "</Folder>\n</Document>\n</kml>\n";
  return out;
}

nlohmann::json geojson_document(const MissionContext& ctx) {
  const GeodeticFrame& geo = require_geodetic(ctx, "GeoJSON");
  if (!geo.has_ellipsoidal_heights()) {
    throw Error("GeoJSON needs ellipsoidal heights (RFC 7946): " + geo.ellipsoidal_unavailable());
  }
  auto position = [&](const Vec3d& p) {
    const Geodetic g = geo.to_geodetic(p);
    return nlohmann::json::array({g.longitude_deg, g.latitude_deg, g.height_m});
  };
  nlohmann::json features = nlohmann::json::array();
  for (std::size_t f = 0; f < ctx.trajectory.flights.size(); ++f) {
    const Flight& flight = ctx.trajectory.flights[f];
    nlohmann::json line = nlohmann::json::array();
    for (const Waypoint& w : flight.waypoints) line.push_back(position(w.position));
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", std::move(line)}}},
                        {"properties",
                         {{"kind", "path"}, {"flight", f + 1}, {"images", flight.images},
                          {"distance_m", flight.distance_m}, {"duration_s", flight.duration_s}}}});
  }
  for (std::size_t f = 0; f < ctx.trajectory.flights.size(); ++f) {
    for (auto v : ctx.trajectory.flights[f].views) {
      const ViewPose& view = ctx.views.at(v);
      features.push_back({{"type", "Feature"},
                          {"geometry", {{"type", "Point"}, {"coordinates", position(view.position)}}},
                          {"properties",
                           {{"kind", "camera"}, {"view", v}, {"flight", f + 1},
                            {"yaw_deg", geo.true_heading_deg(view.position, view.yaw_deg)}, {"pitch_deg", view.pitch_deg}}}});
    }
  }
  return {{"type", "FeatureCollection"}, {"features", std::move(features)}};
}

namespace {

// Litchi flies from a waypoint to the next at the first one's speed, turning heading and gimbal
// on the way: slow enough that neither turns faster than its rate.
double litchi_speed(const MissionContext& ctx, const Waypoint& from, const Waypoint& to) {
  const double length = (to.position - from.position).norm();
  const double turn = std::abs(std::remainder(to.yaw_deg - from.yaw_deg, 360.0));
  const double tilt = std::abs(ctx.gimbal.clamp_pitch(to.pitch_deg) - ctx.gimbal.clamp_pitch(from.pitch_deg));
  const double time = std::max({length / ctx.max_speed_mps, turn / ctx.yaw_rate_deg_s, tilt / ctx.gimbal.rate_deg_s});
  constexpr double kSlowest = 0.1;  // Litchi reads 0 as "the mission's speed"
  return time > 0.0 ? std::clamp(length / time, kSlowest, ctx.max_speed_mps) : ctx.max_speed_mps;
}

}  // namespace

const std::vector<std::string>& litchi_header() {
  static const std::vector<std::string> header = [] {
    std::vector<std::string> h{"latitude",     "longitude",   "altitude(m)", "heading(deg)",
                               "curvesize(m)", "rotationdir", "gimbalmode",  "gimbalpitchangle"};
    for (int i = 1; i <= 15; ++i) {
      h.push_back("actiontype" + std::to_string(i));
      h.push_back("actionparam" + std::to_string(i));
    }
    for (const char* c : {"altitudemode", "speed(m/s)", "poi_latitude", "poi_longitude", "poi_altitude(m)",
                          "poi_altitudemode", "photo_timeinterval", "photo_distinterval"}) {
      h.push_back(c);
    }
    return h;
  }();
  return header;
}

std::vector<std::string> litchi_csv(const MissionContext& ctx, std::size_t flight_index) {
  const GeodeticFrame& geo = require_geodetic(ctx, "Litchi CSV");
  const Flight& flight = flight_at(ctx, flight_index);
  std::string header;
  for (const auto& h : litchi_header()) header += (header.empty() ? "" : ",") + h;
  header += "\n";
  // Litchi takes off by itself: the waypoints between the two home entries.
  std::vector<std::string> rows;
  for (std::size_t i = 1; i + 1 < flight.waypoints.size(); ++i) {
    const Waypoint& w = flight.waypoints[i];
    const Geodetic g = geo.to_geodetic(w.position);
    // Actions: 0 = stay for (ms), 1 = take photo, -1 = none. Gimbal mode 2 interpolates the pitch.
    // At a view the drone stops for the hold (heading and gimbal settle), then takes the photo.
    std::vector<std::pair<int, int>> actions;
    if (w.kind == WaypointKind::View) {
      if (w.hold_s > 0) actions.emplace_back(0, static_cast<int>(std::lround(w.hold_s * 1000.0)));
      actions.emplace_back(1, 0);
    }
    while (actions.size() < 15) actions.emplace_back(-1, 0);
    std::string row = fmt::format("{:.9f},{:.9f},{:.3f},{:.3f},0,0,2,{:.1f}", g.latitude_deg, g.longitude_deg,
                                  relative_altitude(ctx, w.position), heading(ctx, w.position, w.yaw_deg),
                                  ctx.gimbal.clamp_pitch(w.pitch_deg));
    for (const auto& [type, param] : actions) row += fmt::format(",{},{}", type, param);
    row += fmt::format(",0,{:.2f},0,0,0,0,-1,-1\n", litchi_speed(ctx, w, flight.waypoints[i + 1]));
    rows.push_back(std::move(row));
  }
  std::vector<std::string> parts;
  for (std::size_t first = 0; first < rows.size(); first += kLitchiMaxWaypoints) {
    std::string part = header;
    for (std::size_t i = first; i < std::min(rows.size(), first + kLitchiMaxWaypoints); ++i) part += rows[i];
    parts.push_back(std::move(part));
  }
  return parts;
}

}  // namespace reconplan
