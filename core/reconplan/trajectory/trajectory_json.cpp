// trajectory.json: the finished flights, read back by `reconplan export`.
#include <string>

#include "reconplan/trajectory/trajectory.h"
#include "reconplan/util/error.h"
#include "reconplan/util/json_integer.h"

namespace reconplan {
namespace {

const char* kind_name(WaypointKind kind) {
  switch (kind) {
    case WaypointKind::Home: return "home";
    case WaypointKind::View: return "view";
    case WaypointKind::Path: return "path";
  }
  return "path";
}

WaypointKind kind_from_name(const std::string& name) {
  if (name == "home") return WaypointKind::Home;
  if (name == "view") return WaypointKind::View;
  if (name == "path") return WaypointKind::Path;
  throw InputError("trajectory.json: unknown waypoint kind '" + name + "' (expected home, view or path)");
}

nlohmann::json vec_json(const Vec3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

const nlohmann::json& member(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError("trajectory.json: " + where + ": missing key '" + key + "'");
  return j.at(key);
}

/// A count or index member (json_integer: a float such as 3.3e95 is no integer of any type).
template <typename Int>
Int integer_member(const nlohmann::json& j, const char* key, const std::string& where) {
  return json_integer<Int>(member(j, key, where), "trajectory.json: " + where + " '" + key + "'");
}

/// A position of the plan: [x, y, z] in local metres. As in the other readers (view_io.cpp,
/// mesh_format_support.cpp), nothing beyond 1e8 m is a place on Earth in any frame, and such values
/// overflow the single-precision buffers of the report and the mission writers' arithmetic.
Vec3d position_from(const Vec3d& p, const std::string& where) {
  constexpr double kMaxCoordinateM = 1e8;
  if (!(p.cwiseAbs().maxCoeff() <= kMaxCoordinateM))
    throw InputError("trajectory.json: " + where + ": a coordinate is beyond +-1e8 m (the file is corrupt)");
  return p;
}

Vec3d vec_from(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError("trajectory.json: " + where + ": expected [x, y, z]");
  return position_from(Vec3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()), where);
}

}  // namespace

nlohmann::json trajectory_to_json(const Trajectory& t) {
  nlohmann::json j;
  j["format"] = "reconplan-trajectory";
  j["version"] = 1;
  j["frame"] = "local ENU metres (x east, y north, z up); yaw degrees clockwise from north; pitch degrees (-90 nadir)";
  j["home"] = vec_json(t.home);
  j["home_ground_z"] = t.home_ground_z;
  j["distance_m"] = t.distance_m;
  j["duration_s"] = t.duration_s;
  j["images"] = t.images;
  j["details"] = t.details;
  nlohmann::json flights = nlohmann::json::array();
  for (const Flight& f : t.flights) {
    nlohmann::json jf;
    jf["views"] = f.views;
    jf["distance_m"] = f.distance_m;
    jf["duration_s"] = f.duration_s;
    jf["images"] = f.images;
    jf["routed_legs"] = f.routed_legs;
    jf["spline_rerouted_legs"] = f.spline_rerouted_legs;
    jf["polyline_legs"] = f.polyline_legs;
    nlohmann::json wps = nlohmann::json::array();
    for (const Waypoint& w : f.waypoints) {
      nlohmann::json jw{{"kind", kind_name(w.kind)}, {"position", vec_json(w.position)}, {"yaw_deg", w.yaw_deg},
                        {"pitch_deg", w.pitch_deg}, {"view", w.view}};
      if (w.kind == WaypointKind::View) {
        jw["hold_s"] = w.hold_s;
        jw["turn_s"] = w.turn_s;
      }
      wps.push_back(std::move(jw));
    }
    jf["waypoints"] = std::move(wps);
    // Samples as compact rows: x, y, z, yaw_deg, pitch_deg, distance_m, view.
    nlohmann::json rows = nlohmann::json::array();
    for (const PathSample& s : f.samples) {
      rows.push_back({s.position.x(), s.position.y(), s.position.z(), s.yaw_deg, s.pitch_deg, s.distance_m, s.view});
    }
    jf["sample_columns"] = {"x", "y", "z", "yaw_deg", "pitch_deg", "distance_m", "view"};
    jf["samples"] = std::move(rows);
    flights.push_back(std::move(jf));
  }
  j["flights"] = std::move(flights);
  return j;
}

Trajectory trajectory_from_json(const nlohmann::json& j) {
  try {
    if (!j.is_object() || j.value("format", std::string()) != "reconplan-trajectory") {
      throw InputError("trajectory.json: not a reconplan trajectory (missing \"format\": \"reconplan-trajectory\")");
    }
    Trajectory t;
    t.home = vec_from(member(j, "home", "top level"), "home");
    t.home_ground_z = j.value("home_ground_z", t.home.z());
    t.distance_m = member(j, "distance_m", "top level").get<double>();
    t.duration_s = member(j, "duration_s", "top level").get<double>();
    t.images = integer_member<std::size_t>(j, "images", "top level");
    t.details = j.value("details", nlohmann::json::object());
    const auto& flights = member(j, "flights", "top level");
    for (std::size_t fi = 0; fi < flights.size(); ++fi) {
      const std::string where = "flight " + std::to_string(fi);
      const auto& jf = flights[fi];
      Flight f;
      const auto& views = member(jf, "views", where);
      if (!views.is_array()) throw InputError("trajectory.json: " + where + ": 'views' must be an array of view indices");
      for (const auto& v : views) f.views.push_back(json_integer<std::uint32_t>(v, "trajectory.json: " + where + " view"));
      f.distance_m = member(jf, "distance_m", where).get<double>();
      f.duration_s = member(jf, "duration_s", where).get<double>();
      f.images = integer_member<std::size_t>(jf, "images", where);
      f.routed_legs = json_integer_or<std::size_t>(jf, "routed_legs", 0, "trajectory.json: " + where);
      f.spline_rerouted_legs = json_integer_or<std::size_t>(jf, "spline_rerouted_legs", 0, "trajectory.json: " + where);
      f.polyline_legs = json_integer_or<std::size_t>(jf, "polyline_legs", 0, "trajectory.json: " + where);
      for (const auto& jw : member(jf, "waypoints", where)) {
        Waypoint w;
        w.kind = kind_from_name(member(jw, "kind", where + " waypoint").get<std::string>());
        w.position = vec_from(member(jw, "position", where + " waypoint"), where + " waypoint position");
        w.yaw_deg = member(jw, "yaw_deg", where + " waypoint").get<double>();
        w.pitch_deg = member(jw, "pitch_deg", where + " waypoint").get<double>();
        w.view = integer_member<std::int64_t>(jw, "view", where + " waypoint");
        // Older files have no holds: write_missions gives such views the worst-case hold.
        w.hold_s = jw.value("hold_s", 0.0);
        w.turn_s = jw.value("turn_s", 0.0);
        f.waypoints.push_back(w);
      }
      for (const auto& row : member(jf, "samples", where)) {
        if (!row.is_array() || row.size() != 7) throw InputError("trajectory.json: " + where + ": a sample row needs 7 numbers");
        PathSample s;
        s.position = position_from(Vec3d(row[0].get<double>(), row[1].get<double>(), row[2].get<double>()),
                                   where + " sample");
        s.yaw_deg = row[3].get<double>();
        s.pitch_deg = row[4].get<double>();
        s.distance_m = row[5].get<double>();
        s.view = json_integer<std::int64_t>(row[6], "trajectory.json: " + where + " sample view");
        f.samples.push_back(s);
      }
      t.flights.push_back(std::move(f));
    }
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("trajectory.json: malformed (") + e.what() + ")");
  }
}

}  // namespace reconplan
