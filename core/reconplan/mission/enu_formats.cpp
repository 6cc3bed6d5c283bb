// Local outputs: views and trajectory tables, the COLMAP model of the planned cameras.
#include <cmath>

#include <fmt/format.h>

#include "reconplan/mission/mission_formats.h"

namespace reconplan {
namespace {

// Visit position and flight of every view (views not flown get -1).
struct VisitIndex {
  std::vector<int> flight, order;
};

VisitIndex visit_index(const MissionContext& ctx) {
  VisitIndex index{std::vector<int>(ctx.views.size(), -1), std::vector<int>(ctx.views.size(), -1)};
  int order = 0;
  for (std::size_t f = 0; f < ctx.trajectory.flights.size(); ++f) {
    for (auto v : ctx.trajectory.flights[f].views) {
      index.flight.at(v) = static_cast<int>(f) + 1;
      index.order.at(v) = order++;
    }
  }
  return index;
}

// Geodetic columns: latitude, longitude, ellipsoidal height (empty where the frame has none),
// orthometric height, true heading of the local yaw.
constexpr const char* kGeoHeader = ",latitude_deg,longitude_deg,height_m,height_amsl_m,heading_deg";

std::string geo_columns(const MissionContext& ctx, const Vec3d& p, double yaw_deg) {
  if (!ctx.geodetic) return "";
  const Geodetic g = ctx.geodetic->to_geodetic(p);
  return fmt::format(",{:.9f},{:.9f},{},{:.3f},{:.4f}", g.latitude_deg, g.longitude_deg,
                     std::isfinite(g.height_m) ? fmt::format("{:.3f}", g.height_m) : std::string(),
                     ctx.geodetic->orthometric_height(p), ctx.geodetic->true_heading_deg(p, yaw_deg));
}

void add_geodetic(nlohmann::json& j, const MissionContext& ctx, const Vec3d& p, double yaw_deg) {
  if (!ctx.geodetic) return;
  const Geodetic g = ctx.geodetic->to_geodetic(p);
  j["latitude_deg"] = g.latitude_deg;
  j["longitude_deg"] = g.longitude_deg;
  j["height_m"] = std::isfinite(g.height_m) ? nlohmann::json(g.height_m) : nlohmann::json(nullptr);
  j["height_amsl_m"] = ctx.geodetic->orthometric_height(p);
  j["heading_deg"] = ctx.geodetic->true_heading_deg(p, yaw_deg);
}

/// The tangent-plane origin as `reconplan export` reads it back (null for other frames).
nlohmann::json origin_json(const MissionContext& ctx) {
  if (!ctx.geodetic) return nullptr;
  return ctx.geodetic->to_json().value("geodetic_origin", nlohmann::json(nullptr));
}

void add_georeference(nlohmann::json& j, const MissionContext& ctx) {
  j["geodetic_origin"] = origin_json(ctx);
  j["georeference"] = ctx.geodetic ? ctx.geodetic->to_json() : nlohmann::json(nullptr);
}

}  // namespace

std::string views_csv(const MissionContext& ctx) {
  const VisitIndex index = visit_index(ctx);
  std::string out = "# reconplan views: local metres, yaw clockwise from the local +y axis (heading_deg: true), pitch -90 = nadir\n";
  out += "id,x,y,z,yaw_deg,pitch_deg,flight,order";
  if (ctx.geodetic) out += kGeoHeader;
  out += "\n";
  for (std::size_t i = 0; i < ctx.views.size(); ++i) {
    const ViewPose& v = ctx.views[i];
    out += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{},{}{}\n", i, v.position.x(), v.position.y(),
                       v.position.z(), v.yaw_deg, v.pitch_deg, index.flight[i], index.order[i],
                       geo_columns(ctx, v.position, v.yaw_deg));
  }
  return out;
}

nlohmann::json views_json(const MissionContext& ctx) {
  const VisitIndex index = visit_index(ctx);
  nlohmann::json views = nlohmann::json::array();
  for (std::size_t i = 0; i < ctx.views.size(); ++i) {
    const ViewPose& v = ctx.views[i];
    nlohmann::json j{{"id", i},           {"x", v.position.x()},       {"y", v.position.y()},
                     {"z", v.position.z()}, {"yaw_deg", v.yaw_deg},      {"pitch_deg", v.pitch_deg},
                     {"flight", index.flight[i]}, {"order", index.order[i]}};
    add_geodetic(j, ctx, v.position, v.yaw_deg);
    views.push_back(std::move(j));
  }
  nlohmann::json out{{"frame", "local metres; yaw clockwise from the local +y axis; pitch -90 = nadir"},
                     {"views", std::move(views)}};
  add_georeference(out, ctx);
  return out;
}

std::string trajectory_csv(const MissionContext& ctx) {
  std::string out = "# reconplan trajectory samples: local metres, yaw clockwise from the local +y axis (heading_deg: true), pitch -90 = nadir\n";
  out += "flight,x,y,z,yaw_deg,pitch_deg,distance_m,view";
  if (ctx.geodetic) out += kGeoHeader;
  out += "\n";
  for (std::size_t f = 0; f < ctx.trajectory.flights.size(); ++f) {
    for (const PathSample& s : ctx.trajectory.flights[f].samples) {
      out += fmt::format("{},{:.6f},{:.6f},{:.6f},{:.4f},{:.4f},{:.4f},{}{}\n", f + 1, s.position.x(), s.position.y(),
                         s.position.z(), s.yaw_deg, s.pitch_deg, s.distance_m, s.view, geo_columns(ctx, s.position, s.yaw_deg));
    }
  }
  return out;
}

nlohmann::json trajectory_json(const MissionContext& ctx) {
  nlohmann::json j = trajectory_to_json(ctx.trajectory);
  add_georeference(j, ctx);
  j["camera"] = {{"name", ctx.camera.name},
                 {"sensor_width_mm", ctx.camera.sensor_width_mm},
                 {"sensor_height_mm", ctx.camera.sensor_height_mm},
                 {"focal_length_mm", ctx.camera.focal_length_mm},
                 {"width_px", ctx.camera.width_px},
                 {"height_px", ctx.camera.height_px}};
  if (ctx.geofence) {
    j["geofence_enu"] = {{"min", {ctx.geofence->min().x(), ctx.geofence->min().y(), ctx.geofence->min().z()}},
                         {"max", {ctx.geofence->max().x(), ctx.geofence->max().y(), ctx.geofence->max().z()}}};
  }
  j["max_speed_mps"] = ctx.max_speed_mps;
  j["waypoint_hold_s"] = ctx.hold_s;
  if (ctx.geodetic) {
    for (auto& flight : j["flights"]) {
      for (auto& w : flight["waypoints"]) {
        const auto& p = w["position"];
        add_geodetic(w, ctx, Vec3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()),
                     w["yaw_deg"].get<double>());
      }
    }
  }
  return j;
}

std::string colmap_cameras_txt(const Camera& camera) {
  // Square pixels (Camera::focal_length_px), principal point at the image centre.
  const double f = camera.focal_length_px();
  return fmt::format(
      "# Camera list with one line of data per camera:\n"
      "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
      "# Number of cameras: 1\n"
      "1 PINHOLE {} {} {:.10g} {:.10g} {:.10g} {:.10g}\n",
      camera.width_px, camera.height_px, f, f, 0.5 * camera.width_px, 0.5 * camera.height_px);
}

std::string colmap_images_txt(const MissionContext& ctx, std::string_view image_extension) {
  std::size_t count = 0;
  for (const auto& f : ctx.trajectory.flights) count += f.views.size();
  std::string out = fmt::format(
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      "# Number of images: {}, mean observations per image: 0\n",
      count);
  std::size_t id = 1;
  for (const auto& flight : ctx.trajectory.flights) {
    for (auto v : flight.views) {
      const Eigen::Isometry3d cam_from_world = ctx.views.at(v).cam_from_world();
      Eigen::Quaterniond q(cam_from_world.rotation());
      q.normalize();
      if (q.w() < 0) q.coeffs() = -q.coeffs();  // COLMAP's convention: QW >= 0
      const Vec3d t = cam_from_world.translation();
      out += fmt::format("{} {:.12g} {:.12g} {:.12g} {:.12g} {:.10g} {:.10g} {:.10g} 1 view_{:05d}{}\n\n", id++, q.w(),
                         q.x(), q.y(), q.z(), t.x(), t.y(), t.z(), v, image_extension);
    }
  }
  return out;
}

std::string colmap_points3d_txt() {
  return "# 3D point list with one line of data per point:\n"
         "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
         "# Number of points: 0, mean track length: 0\n";
}

}  // namespace reconplan
