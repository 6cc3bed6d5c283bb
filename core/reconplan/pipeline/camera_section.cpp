#include "reconplan/pipeline/camera_section.h"

#include "reconplan/util/error.h"

namespace reconplan {

ParameterSchema camera_schema() {
  ParameterSchema s;
  s.text("preset", "sony-nex7").one_of(camera_preset_names()).describe("camera preset the fields below modify");
  // 0 keeps the preset's value: the schema cannot express "optional" for numbers otherwise.
  s.real("sensor_width_mm", 0.0).min(0.0).with_unit("mm").describe("sensor width (0: preset)");
  s.real("sensor_height_mm", 0.0).min(0.0).with_unit("mm").describe("sensor height (0: preset)");
  s.real("focal_length_mm", 0.0).min(0.0).with_unit("mm").describe("focal length (0: preset)");
  s.integer("width_px", 0).min(0).with_unit("px").describe("image width (0: preset)");
  s.integer("height_px", 0).min(0).with_unit("px").describe("image height (0: preset)");
  return s;
}

Camera camera_from_parameters(const ParameterSet& params) {
  Camera camera = camera_preset(params.get_string("preset"));
  auto override_real = [&](const char* name, double& field) {
    if (params.get_real(name) > 0.0) field = params.get_real(name);
  };
  auto override_int = [&](const char* name, int& field) {
    if (params.get_int(name) > 0) field = static_cast<int>(params.get_int(name));
  };
  override_real("sensor_width_mm", camera.sensor_width_mm);
  override_real("sensor_height_mm", camera.sensor_height_mm);
  override_real("focal_length_mm", camera.focal_length_mm);
  override_int("width_px", camera.width_px);
  override_int("height_px", camera.height_px);
  if (params.was_given("sensor_width_mm") || params.was_given("focal_length_mm") ||
      params.was_given("width_px") || params.was_given("height_px") || params.was_given("sensor_height_mm")) {
    camera.name = params.get_string("preset") + " (modified)";
  }
  try {
    camera.check();
  } catch (const Error& e) {
    params.fail("preset", e.what());
  }
  return camera;
}

}  // namespace reconplan
