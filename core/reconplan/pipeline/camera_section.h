#pragma once
// The `camera` config section: a preset, optionally with fields overridden.
#include "reconplan/camera/camera.h"
#include "reconplan/camera/gimbal.h"
#include "reconplan/config/parameters.h"

namespace reconplan {

ParameterSchema camera_schema();
/// The preset named by `preset` with every field given a non-zero value replaced.
Camera camera_from_parameters(const ParameterSet& params);
/// The preset's gimbal with min_gimbal_pitch_deg, max_gimbal_pitch_deg and gimbal_rate_deg_s
/// replaced where given.
Gimbal gimbal_from_parameters(const ParameterSet& params);

}  // namespace reconplan
