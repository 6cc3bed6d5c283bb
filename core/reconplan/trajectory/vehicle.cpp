#include "reconplan/trajectory/vehicle.h"

#include <cmath>

#include <fmt/format.h>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::vector<VehicleLimits> presets() {
  return {
      {"generic", 5.0, 3.0, 2.0, 60.0},
      {"px4", 5.0, 3.0, 1.5, 45.0},
      {"ardupilot-copter", 5.0, 2.5, 1.5, 60.0},
  };
}

}  // namespace

void VehicleLimits::check() const {
  const auto require_positive = [&](const char* field, double value) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw ConfigError(fmt::format("vehicle '{}': {} must be a positive number, got {}", name, field, value));
    }
  };
  require_positive("max_speed_mps", horizontal_speed_mps);
  require_positive("climb_speed_mps", climb_speed_mps);
  require_positive("descent_speed_mps", descent_speed_mps);
  require_positive("yaw_rate_deg_s", yaw_rate_deg_s);
}

VehicleLimits vehicle_preset(const std::string& name) {
  for (const VehicleLimits& v : presets()) {
    if (v.name == name) return v;
  }
  std::string names;
  for (const std::string& n : vehicle_preset_names()) names += (names.empty() ? "" : ", ") + n;
  throw ConfigError("unknown vehicle preset '" + name + "'; available presets: " + names);
}

std::vector<std::string> vehicle_preset_names() {
  std::vector<std::string> names;
  for (const VehicleLimits& v : presets()) names.push_back(v.name);
  return names;
}

}  // namespace reconplan
