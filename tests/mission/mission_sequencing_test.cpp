// Replays the QGroundControl plans on small simulators of PX4's and ArduPilot's mission logic and
// checks that every photo is taken with the vehicle at its view: within the acceptance radius,
// heading and gimbal pitch set, held still for the settle time.
//
// The simulators follow the autopilots' documented mission semantics, not the writer's code:
//  - PX4 (Mission mode): items run one after another. A NAV_WAYPOINT is reached inside its
//    acceptance radius (param 2, else NAV_ACC_RAD = 2 m; NAV_MC_ALT_RAD = 0.8 m vertically) with
//    the heading of param 4 within MIS_YAW_ERR = 12°, then its hold (param 1, decimal seconds)
//    runs. DO items run at once while the vehicle keeps the last position setpoint.
//  - ArduPilot (AP_Mission + ArduCopter): a NAV command runs until verified (the vehicle at the
//    destination, then the hold param 1 in whole seconds); when it completes, the scan that
//    starts the next NAV command also starts the first DO item after the completed one; the
//    following DO items start one per mission update once the previous one is verified, and
//    those not done when the running NAV command completes are dropped. Starting a waypoint
//    resets the yaw to WP_YAW_BEHAVIOR's default (face the next waypoint); CONDITION_YAW is
//    verified within 2° and re-asserts its heading while verified; CONDITION_DELAY waits param 1 s.
#include <cmath>
#include <map>
#include <optional>

#include <gtest/gtest.h>

#include "mission/mission_fixture.h"

namespace reconplan {
namespace {

using testing::MissionFixture;

constexpr double kDt = 0.02;             // physics step
constexpr double kVehicleYawRate = 60.0;  // deg/s: the fixture's vehicle (generic preset)
constexpr double kGimbalRate = 60.0;      // deg/s: the fixture's camera (sony-nex7 preset)

double angle_error(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

// A multicopter flying straight lines with separate horizontal and vertical speed limits.
struct Vehicle {
  Vec3d position = Vec3d::Zero();
  double heading = 0.0;
  double gimbal = 0.0;
  double gimbal_target = 0.0;
  double speed = 5.0, climb = 3.0, descent = 2.0;
  bool image_mode = false;
  double time = 0.0;
  double still_since = 0.0;  // last time it moved, turned or tilted

  void step(const Vec3d& target, std::optional<double> heading_target, double yaw_rate) {
    const Vec3d d = target - position;
    double f = 1.0;
    const double horizontal = d.head<2>().norm();
    if (horizontal > 0.0) f = std::min(f, speed * kDt / horizontal);
    if (d.z() > 0.0) f = std::min(f, climb * kDt / d.z());
    if (d.z() < 0.0) f = std::min(f, descent * kDt / -d.z());
    bool moved = d.norm() > 1e-9;
    position += f * d;
    if (heading_target) {
      const double error = std::remainder(*heading_target - heading, 360.0);
      const double turn = std::clamp(error, -yaw_rate * kDt, yaw_rate * kDt);
      if (std::abs(turn) > 1e-9) moved = true;
      heading = std::fmod(heading + turn + 360.0, 360.0);
    }
    const double tilt = std::clamp(gimbal_target - gimbal, -kGimbalRate * kDt, kGimbalRate * kDt);
    if (std::abs(tilt) > 1e-9) moved = true;
    gimbal += tilt;
    time += kDt;
    if (moved) still_since = time;
  }
};

struct Capture {
  std::int64_t view = -1;
  Vec3d position;
  double heading, gimbal, still_s, time;
  bool image_mode;
};

// What both simulators share: the items and their positions in ENU.
class PlanReplay {
 public:
  PlanReplay(const MissionFixture& fx, const nlohmann::json& plan) : fx_(fx), items_(plan.at("mission").at("items")) {
    vehicle_.position = fx.home;
  }
  const nlohmann::json& item(std::size_t i) const { return items_.at(i); }
  std::size_t size() const { return items_.size(); }
  int command(std::size_t i) const { return item(i).at("command").get<int>(); }
  double param(std::size_t i, int k) const { return item(i).at("params").at(k).get<double>(); }
  bool has_param(std::size_t i, int k) const { return item(i).at("params").at(k).is_number(); }
  Vec3d target(std::size_t i) const {
    // Altitudes are relative to the take-off point (the fixture's ground is at z = 0).
    const double alt = param(i, 6) + fx_.trajectory.home_ground_z;
    const Vec3d enu = fx_.converter.to_enu({param(i, 4), param(i, 5), fx_.origin.height_m + alt});
    return Vec3d(enu.x(), enu.y(), alt);
  }
  void capture(std::size_t i) {
    ASSERT_TRUE(has_param(i, 3));
    captures_.push_back({static_cast<std::int64_t>(param(i, 3)) - 1, vehicle_.position, vehicle_.heading,
                         vehicle_.gimbal, vehicle_.time - vehicle_.still_since, vehicle_.time, vehicle_.image_mode});
  }
  Vehicle vehicle_;
  std::vector<Capture> captures_;

 private:
  const MissionFixture& fx_;
  const nlohmann::json& items_;
};

// PX4 Mission mode.
std::vector<Capture> fly_px4(const MissionFixture& fx, const nlohmann::json& plan, double* flight_s) {
  PlanReplay r(fx, plan);
  Vehicle& v = r.vehicle_;
  Vec3d setpoint = v.position;
  std::optional<double> heading_setpoint;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const int cmd = r.command(i);
    if (cmd == mav::kCmdNavTakeoff || cmd == mav::kCmdNavWaypoint || cmd == mav::kCmdNavLand) {
      setpoint = cmd == mav::kCmdNavTakeoff ? Vec3d(v.position.x(), v.position.y(), r.param(i, 6))
                                             : r.target(i);
      if (cmd == mav::kCmdNavLand) setpoint.z() = fx.trajectory.home_ground_z;
      if (cmd == mav::kCmdNavWaypoint && r.has_param(i, 3)) heading_setpoint = r.param(i, 3);
      const double radius = cmd == mav::kCmdNavWaypoint && r.param(i, 1) > 0.0 ? r.param(i, 1) : 2.0;
      const double hold = cmd == mav::kCmdNavWaypoint ? r.param(i, 0) : 0.0;
      std::optional<double> reached_at;
      for (int guard = 0; guard < 100000; ++guard) {
        v.step(setpoint, heading_setpoint, kVehicleYawRate);
        const Vec3d d = setpoint - v.position;
        const bool inside = d.head<2>().norm() <= radius && std::abs(d.z()) <= (cmd == mav::kCmdNavLand ? 0.01 : 0.8);
        const bool heading_ok = !heading_setpoint || cmd != mav::kCmdNavWaypoint || angle_error(v.heading, *heading_setpoint) <= 12.0;
        if (!reached_at && inside && heading_ok) reached_at = v.time;
        if (reached_at && v.time - *reached_at >= hold) break;
      }
      EXPECT_TRUE(reached_at.has_value()) << "item " << i << " never reached";
    } else if (cmd == mav::kCmdDoChangeSpeed) {
      v.speed = r.param(i, 1);
    } else if (cmd == mav::kCmdSetCameraMode) {
      v.image_mode = r.param(i, 1) == mav::kCameraModeImage;
    } else if (cmd == mav::kCmdDoGimbalManagerPitchYaw) {
      v.gimbal_target = r.param(i, 0);
    } else if (cmd == mav::kCmdImageStartCapture) {
      r.capture(i);
    } else {
      ADD_FAILURE() << "PX4 replay: command " << cmd << " at item " << i << " is not modelled";
    }
    v.step(setpoint, heading_setpoint, kVehicleYawRate);  // one navigator cycle per item
  }
  *flight_s = v.time;
  return r.captures_;
}

// ArduPilot: AP_Mission's command queues driving ArduCopter's Auto mode.
class ArduPilotReplay {
 public:
  ArduPilotReplay(const MissionFixture& fx, const nlohmann::json& plan) : fx_(fx), r_(fx, plan) {}

  std::vector<Capture> fly(double* flight_s) {
    advance_nav();
    for (int guard = 0; guard < 2'000'000 && !complete_; ++guard) {
      if (guard % 5 == 0) update();  // AP_Mission::update at 10 Hz
      std::optional<double> heading;
      if (yaw_fixed_) {
        heading = fixed_heading_;
      } else if ((destination_ - r_.vehicle_.position).head<2>().norm() > 2.0) {
        const Vec3d d = destination_ - r_.vehicle_.position;  // WP_YAW_BEHAVIOR: face the next waypoint
        heading = wrap_yaw_deg(std::atan2(d.x(), d.y()) * 180.0 / M_PI);
      }
      r_.vehicle_.step(destination_, heading, yaw_fixed_ ? fixed_rate_ : kVehicleYawRate);
    }
    EXPECT_TRUE(complete_) << "the ArduPilot mission never completed";
    *flight_s = r_.vehicle_.time;
    return r_.captures_;
  }

 private:
  bool is_nav(std::size_t i) const {
    const int c = r_.command(i);
    return c == mav::kCmdNavWaypoint || c == mav::kCmdNavTakeoff || c == mav::kCmdNavLand;
  }

  void update() {
    if (nav_ < 0 || verify_nav()) advance_nav();
    if (complete_) return;
    if (do_ < 0 || !do_loaded_) {
      advance_do();
    } else if (verify_do()) {
      do_loaded_ = false;
    }
  }

  void advance_nav() {
    do_ = -1;
    do_loaded_ = false;
    do_all_done_ = false;
    for (std::size_t i = static_cast<std::size_t>(nav_ + 1); i < r_.size(); ++i) {
      if (is_nav(i)) {
        nav_ = static_cast<int>(i);
        start_nav(i);
        return;
      }
      if (!do_loaded_) {
        do_ = static_cast<int>(i);
        do_loaded_ = true;
        start_do(i);
      }
    }
    complete_ = true;
  }

  void advance_do() {
    if (do_all_done_) return;
    const std::size_t i = do_ < 0 ? 0 : static_cast<std::size_t>(do_ + 1);
    if (i >= r_.size() || is_nav(i)) {
      do_all_done_ = true;
      return;
    }
    do_ = static_cast<int>(i);
    do_loaded_ = true;
    start_do(i);
  }

  void start_nav(std::size_t i) {
    Vehicle& v = r_.vehicle_;
    const int c = r_.command(i);
    if (c == mav::kCmdNavTakeoff) {
      destination_ = Vec3d(v.position.x(), v.position.y(), r_.param(i, 6));
    } else if (c == mav::kCmdNavLand) {
      destination_ = Vec3d(v.position.x(), v.position.y(), fx_.trajectory.home_ground_z);
    } else {
      destination_ = r_.target(i);
      yaw_fixed_ = false;  // wp_start: the yaw goes back to WP_YAW_BEHAVIOR's default
    }
    loiter_time_max_ = c == mav::kCmdNavWaypoint ? static_cast<int>(r_.param(i, 0)) : 0;  // uint16 in storage
    reached_at_.reset();
  }

  bool verify_nav() {
    const Vehicle& v = r_.vehicle_;
    if ((destination_ - v.position).norm() > 1e-3) return false;
    if (!reached_at_) reached_at_ = v.time;
    return std::floor(v.time - *reached_at_ + 1e-9) >= loiter_time_max_;
  }

  void start_do(std::size_t i) {
    Vehicle& v = r_.vehicle_;
    switch (r_.command(i)) {
      case mav::kCmdConditionYaw:
        ASSERT_EQ(r_.param(i, 3), 0.0) << "relative headings are not modelled";
        yaw_fixed_ = true;
        fixed_heading_ = r_.param(i, 0);
        fixed_rate_ = r_.param(i, 1) > 0.0 ? std::min(r_.param(i, 1), kVehicleYawRate) : kVehicleYawRate;
        break;
      case mav::kCmdConditionDelay: delay_until_ = v.time + r_.param(i, 0); break;
      case mav::kCmdDoMountControl: v.gimbal_target = r_.param(i, 0); break;
      case mav::kCmdDoChangeSpeed: v.speed = r_.param(i, 1); break;
      case mav::kCmdSetCameraMode: v.image_mode = r_.param(i, 1) == mav::kCameraModeImage; break;
      case mav::kCmdImageStartCapture: r_.capture(i); break;
      default: ADD_FAILURE() << "ArduPilot replay: command " << r_.command(i) << " at item " << i << " is not modelled";
    }
  }

  bool verify_do() {
    const std::size_t i = static_cast<std::size_t>(do_);
    if (r_.command(i) == mav::kCmdConditionYaw) {
      yaw_fixed_ = true;  // re-asserted: the waypoint controller retakes the yaw at each waypoint
      fixed_heading_ = r_.param(i, 0);
      return angle_error(r_.vehicle_.heading, fixed_heading_) <= 2.0;
    }
    if (r_.command(i) == mav::kCmdConditionDelay) return r_.vehicle_.time > delay_until_;
    return true;
  }

  const MissionFixture& fx_;
  PlanReplay r_;
  int nav_ = -1, do_ = -1;
  bool do_loaded_ = false, do_all_done_ = false, complete_ = false;
  Vec3d destination_ = Vec3d::Zero();
  int loiter_time_max_ = 0;
  std::optional<double> reached_at_;
  bool yaw_fixed_ = false;
  double fixed_heading_ = 0.0, fixed_rate_ = kVehicleYawRate, delay_until_ = 0.0;
};

void expect_photos_at_views(const MissionFixture& fx, QgcFlavour flavour) {
  const auto ctx = fx.context();
  const FlightOptions& flights = fx.flight_options;
  for (std::size_t f = 0; f < fx.trajectory.flights.size(); ++f) {
    const Flight& flight = fx.trajectory.flights[f];
    const nlohmann::json plan = nlohmann::json::parse(qgc_plan(ctx, f, flavour).dump());
    double flight_s = 0.0;
    const std::vector<Capture> captures = flavour == QgcFlavour::Px4 ? fly_px4(fx, plan, &flight_s)
                                                                      : ArduPilotReplay(fx, plan).fly(&flight_s);
    ASSERT_EQ(captures.size(), flight.views.size()) << "flight " << f + 1;
    std::map<std::int64_t, int> seen;
    for (const Capture& c : captures) {
      ASSERT_GE(c.view, 0);
      ++seen[c.view];
      const ViewPose& view = fx.views.at(static_cast<std::size_t>(c.view));
      SCOPED_TRACE("flight " + std::to_string(f + 1) + ", view " + std::to_string(c.view));
      EXPECT_TRUE(c.image_mode) << "the camera was not put in image mode before the capture";
      EXPECT_LE((c.position - view.position).norm(), flights.acceptance_radius_m);
      EXPECT_LE(angle_error(c.heading, view.yaw_deg), 1.0);
      EXPECT_NEAR(c.gimbal, flights.gimbal.clamp_pitch(view.pitch_deg), 0.5);
      EXPECT_GE(c.still_s, flights.waypoint_hold_s - 1e-6) << "the vehicle had not settled";
    }
    for (auto v : flight.views) EXPECT_EQ(seen[v], 1) << "view " << v;
    // The flown time stays within the estimate the battery split used (up to one 10 Hz mission
    // update per item, the replay's granularity).
    EXPECT_LE(flight_s, flight.duration_s + 0.1 * static_cast<double>(plan.at("mission").at("items").size()))
        << "flight " << f + 1;
    EXPECT_LE(flight.duration_s, flights.max_flight_time_s);
  }
}

TEST(MissionSequencing, Px4TakesEveryPhotoAtItsView) { expect_photos_at_views(MissionFixture(120.0), QgcFlavour::Px4); }

TEST(MissionSequencing, ArduPilotTakesEveryPhotoAtItsView) {
  expect_photos_at_views(MissionFixture(120.0), QgcFlavour::ArduPilot);
}

TEST(MissionSequencing, SpeedCameraModeAndAcceptanceRadiusAreExplicit) {
  const MissionFixture fx;
  for (QgcFlavour flavour : {QgcFlavour::Px4, QgcFlavour::ArduPilot}) {
    const nlohmann::json plan = nlohmann::json::parse(qgc_plan(fx.context(), 0, flavour).dump());
    const auto& items = plan.at("mission").at("items");
    std::optional<std::size_t> speed, mode, first_capture;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const int c = items[i].at("command");
      if (c == mav::kCmdDoChangeSpeed && !speed) speed = i;
      if (c == mav::kCmdSetCameraMode && !mode) mode = i;
      if (c == mav::kCmdImageStartCapture && !first_capture) first_capture = i;
      if (c == mav::kCmdNavWaypoint) {
        EXPECT_DOUBLE_EQ(items[i].at("params")[1].get<double>(), 0.5);
      }
    }
    ASSERT_TRUE(speed && mode && first_capture);
    EXPECT_LT(*speed, *first_capture);
    EXPECT_LT(*mode, *first_capture);
    EXPECT_EQ(items[*speed].at("params")[0].get<int>(), mav::kSpeedTypeGround);
    EXPECT_DOUBLE_EQ(items[*speed].at("params")[1].get<double>(), 5.0);
  }
}

}  // namespace
}  // namespace reconplan
