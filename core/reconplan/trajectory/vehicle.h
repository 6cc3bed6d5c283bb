#pragma once
// What the vehicle can do, for the flight-time model and the mission holds: horizontal, climb and
// descent speeds and the yaw rate. Presets match common firmware defaults (flights.vehicle); the
// flights section overrides single values.
#include <string>
#include <vector>

namespace reconplan {

struct VehicleLimits {
  std::string name = "generic";
  double horizontal_speed_mps = 5.0;
  double climb_speed_mps = 3.0;
  double descent_speed_mps = 2.0;
  double yaw_rate_deg_s = 60.0;

  /// Throws ConfigError naming the bad field if a value is non-positive or not finite.
  void check() const;
};

/// Built-in presets:
///  - "generic": 5 m/s horizontal, 3 m/s up, 2 m/s down, 60 deg/s yaw (a cautious multicopter);
///  - "px4": PX4 multicopter mission defaults (MPC_XY_CRUISE 5, MPC_Z_V_AUTO_UP 3,
///    MPC_Z_V_AUTO_DN 1.5, MPC_YAWRAUTO_MAX 45);
///  - "ardupilot-copter": ArduCopter defaults (WPNAV_SPEED_UP 2.5, WPNAV_SPEED_DN 1.5, yaw slew
///    ATC_SLEW_YAW 60 deg/s; the horizontal speed is the mission's DO_CHANGE_SPEED, 5 m/s here).
/// Throws ConfigError listing the names otherwise.
VehicleLimits vehicle_preset(const std::string& name);
std::vector<std::string> vehicle_preset_names();

}  // namespace reconplan
