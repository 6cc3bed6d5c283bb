#include "reconplan/engine/engine_config.h"

namespace reconplan {

const OptionSchema<EngineOptions>& engine_option_schema() {
  static const OptionSchema<EngineOptions> schema = [] {
    using O = EngineOptions;
    OptionSchema<O> s;
    s.field("h_max", [](O& o) -> float& { return o.objective.h_max; }).min(1e-6)
        .describe("target reconstructability (Eq. 7)");
    s.field("lambda", [](O& o) -> float& { return o.objective.lambda; }).min(0.0)
        .describe("extra cost of an unseen sample (Eq. 7)");
    s.field("fov_margin_deg", &O::fov_margin_deg).range(0.0, 90.0).with_unit("deg")
        .describe("FOV reduction for visibility during planning");
    s.field("min_pitch_deg", &O::min_pitch_deg).range(-90.0, 90.0).with_unit("deg")
        .describe("lowest gimbal pitch searched");
    s.field("max_pitch_deg", &O::max_pitch_deg).range(-90.0, 90.0).with_unit("deg")
        .describe("highest gimbal pitch searched");
    s.field("histogram_subdivisions", &O::histogram_subdivisions).range(0, 6)
        .describe("icosahedron subdivisions of the spherical histograms");
    s.field("orientation_resolution_deg", &O::orientation_resolution_deg).range(0.1, 45.0).with_unit("deg")
        .describe("final orientation grid");
    s.field("max_observation_angle_deg", &O::max_observation_angle_deg).range(1.0, 90.0).with_unit("deg")
        .describe("a sample faces a camera below this angle to its normal");
    s.field("threads", &O::threads).range(0, 4096).describe("CPU threads of the engine; 0: all hardware threads");
    s.rule("min_pitch_deg", [](const O& o) {
      return o.min_pitch_deg <= o.max_pitch_deg ? std::string()
                                                : "min_pitch_deg (" + std::to_string(o.min_pitch_deg) +
                                                      ") must not exceed max_pitch_deg (" +
                                                      std::to_string(o.max_pitch_deg) + ")";
    });
    return s;
  }();
  return schema;
}

ParameterSchema engine_schema() { return engine_option_schema().schema(); }

EngineOptions engine_options(const ParameterSet& params) { return engine_option_schema().read(params); }

}  // namespace reconplan
