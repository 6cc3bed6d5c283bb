#pragma once
// The `engine` config section (configs/default.yaml) bound to EngineOptions:
//
// | key                        | default | unit | meaning                                                  |
// |----------------------------|---------|------|----------------------------------------------------------|
// | h_max                      | 3       |      | target reconstructability (Eq. 7)                         |
// | lambda                     | 1       |      | extra cost of an unseen sample (Eq. 7)                    |
// | fov_margin_deg             | 1       | deg  | FOV reduction for visibility during planning (§4.3)       |
// | min_pitch_deg              | -90     | deg  | gimbal range searched for orientations                    |
// | max_pitch_deg              | 0       | deg  |                                                           |
// | histogram_subdivisions     | 3       |      | icosahedron subdivisions of the spherical histograms       |
// | orientation_resolution_deg | 2.5     | deg  | final orientation grid (§4.3)                             |
// | max_observation_angle_deg  | 85      | deg  | a sample faces a camera below this angle to its normal     |
// | threads                    | 0       |      | CPU threads of the engine; 0: all                         |
#include "reconplan/config/parameters.h"
#include "reconplan/engine/backend.h"

namespace reconplan {

ParameterSchema engine_schema();
/// Options from a section bound against engine_schema(); inconsistent values (min_pitch_deg >
/// max_pitch_deg) are reported at their location.
EngineOptions engine_options(const ParameterSet& params);

}  // namespace reconplan
