#pragma once
// The `camera` config section: a preset, optionally with fields overridden.
#include "reconplan/camera/camera.h"
#include "reconplan/camera/gimbal.h"
#include <string>

#include "reconplan/config/parameters.h"

namespace reconplan {

/// The section's values: the preset and the fields that replace the preset's (0 or not given:
/// the preset's).
struct CameraSection {
  std::string preset = "sony-nex7";
  double sensor_width_mm = 0.0;
  double sensor_height_mm = 0.0;
  double focal_length_mm = 0.0;
  int width_px = 0;
  int height_px = 0;
  Gimbal gimbal;  ///< replaces the preset's gimbal where a key is given
};

ParameterSchema camera_schema();
/// The preset named by `preset` with every field given a non-zero value replaced.
Camera camera_from_parameters(const ParameterSet& params);
/// The preset's gimbal with min_gimbal_pitch_deg, max_gimbal_pitch_deg and gimbal_rate_deg_s
/// replaced where given.
Gimbal gimbal_from_parameters(const ParameterSet& params);

}  // namespace reconplan
