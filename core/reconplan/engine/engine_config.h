#pragma once
// The `engine` config section (configs/default.yaml) bound to EngineOptions; its parameters are
// listed in docs/parameters.md.
#include "reconplan/config/option_schema.h"
#include "reconplan/config/parameters.h"
#include "reconplan/engine/backend.h"

namespace reconplan {

/// Each EngineOptions member's key, default, range and description.
const OptionSchema<EngineOptions>& engine_option_schema();
ParameterSchema engine_schema();
/// Options from a section bound against engine_schema(); inconsistent values (min_pitch_deg >
/// max_pitch_deg) are reported at their location.
EngineOptions engine_options(const ParameterSet& params);

}  // namespace reconplan
