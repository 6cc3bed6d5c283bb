#include "reconplan/camera/camera.h"

#include <cmath>
#include <sstream>

#include "reconplan/util/error.h"

namespace reconplan {

double Camera::horizontal_fov_rad() const {
  return 2.0 * std::atan(sensor_width_mm / (2.0 * focal_length_mm));
}

double Camera::vertical_fov_rad() const {
  return 2.0 * std::atan(sensor_height_mm / (2.0 * focal_length_mm));
}

double Camera::focal_length_px() const { return focal_length_mm * width_px / sensor_width_mm; }

double Camera::gsd_at_distance(double distance_m) const { return distance_m / focal_length_px(); }

double Camera::distance_for_gsd(double gsd_m) const { return gsd_m * focal_length_px(); }

double Camera::footprint_width_m(double distance_m) const {
  return distance_m * sensor_width_mm / focal_length_mm;
}

double Camera::footprint_height_m(double distance_m) const {
  return distance_m * sensor_height_mm / focal_length_mm;
}

void Camera::check() const {
  const auto require_positive = [&](const char* field, double value) {
    if (!(std::isfinite(value) && value > 0.0)) {
      std::ostringstream s;
      s << "camera '" << name << "': " << field << " must be a positive finite number (got "
        << value << ")";
      throw ConfigError(s.str());
    }
  };
  require_positive("sensor_width_mm", sensor_width_mm);
  require_positive("sensor_height_mm", sensor_height_mm);
  require_positive("focal_length_mm", focal_length_mm);
  require_positive("width_px", width_px);
  require_positive("height_px", height_px);
}

namespace {

std::vector<Camera> presets() {
  // The paper's camera (Smith et al. 2018, §5): Sony NEX-7 with a 30 mm lens.
  Camera nex7;
  nex7.name = "sony-nex7";
  nex7.sensor_width_mm = 23.5;
  nex7.sensor_height_mm = 15.6;
  nex7.focal_length_mm = 30.0;
  nex7.width_px = 6000;
  nex7.height_px = 4000;
  // DJI Phantom 4 Pro: 1" sensor, 8.8 mm lens (24 mm equivalent), 3:2 images.
  Camera p4p;
  p4p.name = "dji-phantom4pro";
  p4p.sensor_width_mm = 13.2;
  p4p.sensor_height_mm = 8.8;
  p4p.focal_length_mm = 8.8;
  p4p.width_px = 5472;
  p4p.height_px = 3648;
  return {nex7, p4p};
}

}  // namespace

Camera camera_preset(const std::string& name) {
  for (const Camera& camera : presets()) {
    if (camera.name == name) return camera;
  }
  std::string names;
  for (const std::string& n : camera_preset_names()) names += (names.empty() ? "" : ", ") + n;
  throw ConfigError("unknown camera preset '" + name + "'; available presets: " + names);
}

std::vector<std::string> camera_preset_names() {
  std::vector<std::string> names;
  for (const Camera& camera : presets()) names.push_back(camera.name);
  return names;
}

}  // namespace reconplan
