#include "reconplan/camera/gimbal.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reconplan/camera/camera.h"
#include "reconplan/util/error.h"

namespace reconplan {

double Gimbal::clamp_pitch(double pitch_deg) const { return std::clamp(pitch_deg, min_pitch_deg, max_pitch_deg); }

void Gimbal::check() const {
  for (const auto& [name, value] : {std::pair{"min_gimbal_pitch_deg", min_pitch_deg}, std::pair{"max_gimbal_pitch_deg", max_pitch_deg}}) {
    if (!std::isfinite(value) || value < -90.0 || value > 90.0) {
      throw ConfigError(fmt::format("camera.{} must lie in [-90, 90] degrees, got {}", name, value));
    }
  }
  if (!(min_pitch_deg < max_pitch_deg)) {
    throw ConfigError(fmt::format("camera.min_gimbal_pitch_deg ({}) must be below camera.max_gimbal_pitch_deg ({})",
                                  min_pitch_deg, max_pitch_deg));
  }
  if (!(std::isfinite(rate_deg_s) && rate_deg_s > 0.0)) {
    throw ConfigError(fmt::format("camera.gimbal_rate_deg_s must be a positive number, got {}", rate_deg_s));
  }
}

Gimbal gimbal_preset(const std::string& camera_preset_name) {
  camera_preset(camera_preset_name);  // throws the list of presets for an unknown name
  if (camera_preset_name == "dji-phantom4pro") return Gimbal{-90.0, 30.0, 90.0};
  return Gimbal{-90.0, 30.0, 60.0};
}

}  // namespace reconplan
