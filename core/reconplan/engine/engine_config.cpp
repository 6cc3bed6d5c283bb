#include "reconplan/engine/engine_config.h"

namespace reconplan {

ParameterSchema engine_schema() {
  const EngineOptions d;
  ParameterSchema s;
  s.real("h_max", d.objective.h_max).min(1e-6).describe("target reconstructability (Eq. 7)");
  s.real("lambda", d.objective.lambda).min(0.0).describe("extra cost of an unseen sample (Eq. 7)");
  s.real("fov_margin_deg", d.fov_margin_deg).range(0.0, 90.0).with_unit("deg").describe("FOV reduction for visibility during planning");
  s.real("min_pitch_deg", d.min_pitch_deg).range(-90.0, 90.0).with_unit("deg").describe("lowest gimbal pitch searched");
  s.real("max_pitch_deg", d.max_pitch_deg).range(-90.0, 90.0).with_unit("deg").describe("highest gimbal pitch searched");
  s.integer("histogram_subdivisions", d.histogram_subdivisions).range(0, 6).describe("icosahedron subdivisions of the spherical histograms");
  s.real("orientation_resolution_deg", d.orientation_resolution_deg).range(0.1, 45.0).with_unit("deg").describe("final orientation grid");
  s.real("max_observation_angle_deg", d.max_observation_angle_deg).range(1.0, 90.0).with_unit("deg").describe("a sample faces a camera below this angle to its normal");
  s.integer("threads", d.threads).range(0, 4096).describe("CPU threads of the engine; 0: all hardware threads");
  return s;
}

EngineOptions engine_options(const ParameterSet& p) {
  EngineOptions o;
  o.objective.h_max = static_cast<float>(p.get_real("h_max"));
  o.objective.lambda = static_cast<float>(p.get_real("lambda"));
  o.fov_margin_deg = p.get_real("fov_margin_deg");
  o.min_pitch_deg = p.get_real("min_pitch_deg");
  o.max_pitch_deg = p.get_real("max_pitch_deg");
  o.histogram_subdivisions = static_cast<int>(p.get_int("histogram_subdivisions"));
  o.orientation_resolution_deg = p.get_real("orientation_resolution_deg");
  o.max_observation_angle_deg = p.get_real("max_observation_angle_deg");
  o.threads = static_cast<int>(p.get_int("threads"));
  if (o.min_pitch_deg > o.max_pitch_deg) {
    p.fail("min_pitch_deg", "min_pitch_deg (" + std::to_string(o.min_pitch_deg) + ") must not exceed max_pitch_deg (" +
                                std::to_string(o.max_pitch_deg) + ")");
  }
  return o;
}

}  // namespace reconplan
