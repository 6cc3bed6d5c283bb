#include "reconplan/pipeline/camera_section.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reconplan/config/option_schema.h"
#include "reconplan/util/error.h"

namespace reconplan {

namespace {

const OptionSchema<CameraSection>& camera_option_schema() {
  static const OptionSchema<CameraSection> schema = [] {
    using O = CameraSection;
    OptionSchema<O> s;
    s.field("preset", &O::preset).one_of(camera_preset_names()).describe("camera preset the fields below modify");
    // 0 keeps the preset's value: the schema cannot express "optional" for numbers otherwise.
    // The upper bounds are physical: medium format sensors are 44-54 mm wide, and no drone
    // camera has a 2 m lens or a 100000 px wide image. A value beyond them is a unit mistake.
    s.field("sensor_width_mm", &O::sensor_width_mm).range(0.0, 100.0).with_unit("mm").describe("sensor width (0: preset)");
    s.field("sensor_height_mm", &O::sensor_height_mm).range(0.0, 100.0).with_unit("mm")
        .describe("sensor height (0: preset)");
    s.field("focal_length_mm", &O::focal_length_mm).range(0.0, 2000.0).with_unit("mm")
        .describe("focal length (0: preset)");
    s.field("width_px", &O::width_px).range(0, 100000).with_unit("px").describe("image width (0: preset)");
    s.field("height_px", &O::height_px).range(0, 100000).with_unit("px").describe("image height (0: preset)");
    s.field("min_gimbal_pitch_deg", [](O& o) -> double& { return o.gimbal.min_pitch_deg; }).range(-90, 90)
        .with_unit("deg").describe("lowest gimbal pitch (default: the preset's; -90 = nadir)");
    s.field("max_gimbal_pitch_deg", [](O& o) -> double& { return o.gimbal.max_pitch_deg; }).range(-90, 90)
        .with_unit("deg").describe("highest gimbal pitch (default: the preset's); mission pitches are clamped to the range");
    s.field("gimbal_rate_deg_s", [](O& o) -> double& { return o.gimbal.rate_deg_s; }).range(1, 720)
        .with_unit("deg/s").describe("gimbal tilt rate (default: the preset's)");
    return s;
  }();
  return schema;
}

}  // namespace

ParameterSchema camera_schema() { return camera_option_schema().schema(); }

Gimbal gimbal_from_parameters(const ParameterSet& params) {
  const CameraSection section = camera_option_schema().read(params);
  Gimbal gimbal = gimbal_preset(section.preset);
  if (params.was_given("min_gimbal_pitch_deg")) gimbal.min_pitch_deg = section.gimbal.min_pitch_deg;
  if (params.was_given("max_gimbal_pitch_deg")) gimbal.max_pitch_deg = section.gimbal.max_pitch_deg;
  if (params.was_given("gimbal_rate_deg_s")) gimbal.rate_deg_s = section.gimbal.rate_deg_s;
  try {
    gimbal.check();
  } catch (const Error& e) {
    params.fail(params.was_given("min_gimbal_pitch_deg") ? "min_gimbal_pitch_deg" : "max_gimbal_pitch_deg", e.what());
  }
  return gimbal;
}

Camera camera_from_parameters(const ParameterSet& params) {
  const CameraSection section = camera_option_schema().read(params);
  Camera camera = camera_preset(section.preset);
  auto override = [](auto given, auto& field) {
    if (given > 0) field = given;
  };
  override(section.sensor_width_mm, camera.sensor_width_mm);
  override(section.sensor_height_mm, camera.sensor_height_mm);
  override(section.focal_length_mm, camera.focal_length_mm);
  override(section.width_px, camera.width_px);
  override(section.height_px, camera.height_px);
  if (params.was_given("sensor_width_mm") || params.was_given("focal_length_mm") ||
      params.was_given("width_px") || params.was_given("height_px") || params.was_given("sensor_height_mm")) {
    camera.name = section.preset + " (modified)";
  }
  try {
    camera.check();
  } catch (const Error& e) {
    params.fail("preset", e.what());
  }
  // reconplan models a rectilinear (pinhole) camera; beyond about 150 degrees a lens is a fisheye
  // and the model's footprints and visibility are meaningless.
  constexpr double kMaxFieldOfViewDeg = 150.0;
  const double fov_deg = 2.0 * std::atan(0.5 * std::max(camera.sensor_width_mm, camera.sensor_height_mm) /
                                         camera.focal_length_mm) * 180.0 / 3.14159265358979323846;
  if (fov_deg > kMaxFieldOfViewDeg) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "the field of view is %.1f degrees (sensor %.3g x %.3g mm, focal length %.3g mm), beyond the %.0f "
                  "degrees of a rectilinear lens: check the units (focal_length_mm and sensor sizes are millimetres)",
                  fov_deg, camera.sensor_width_mm, camera.sensor_height_mm, camera.focal_length_mm, kMaxFieldOfViewDeg);
    params.fail(params.was_given("focal_length_mm") ? "focal_length_mm" : "sensor_width_mm", text);
  }
  return camera;
}

}  // namespace reconplan
