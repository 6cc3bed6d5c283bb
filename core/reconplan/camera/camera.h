#pragma once
// Pinhole camera intrinsics from sensor size, focal length and resolution.
#include <string>
#include <vector>

namespace reconplan {

struct Camera {
  std::string name = "sony-nex7";
  double sensor_width_mm = 23.5;
  double sensor_height_mm = 15.6;
  double focal_length_mm = 30.0;
  int width_px = 6000;
  int height_px = 4000;

  double horizontal_fov_rad() const;   ///< full angle across the image width
  double vertical_fov_rad() const;     ///< full angle across the image height
  double focal_length_px() const;      ///< focal length in pixels (square pixels assumed from width)
  /// Ground sample distance (m/px) of a fronto-parallel surface at `distance_m`.
  double gsd_at_distance(double distance_m) const;
  /// Distance at which the ground sample distance is `gsd_m`.
  double distance_for_gsd(double gsd_m) const;
  /// Image footprint (width, height in m) of a fronto-parallel plane at `distance_m`.
  double footprint_width_m(double distance_m) const;
  double footprint_height_m(double distance_m) const;

  /// Throws ConfigError naming the bad field if a value is non-positive or not finite.
  void check() const;
};

/// Built-in presets: "sony-nex7" (the paper's camera) and "dji-phantom4pro" (1" sensor,
/// 13.2 × 8.8 mm, 8.8 mm lens, 5472 × 3648 px). Throws ConfigError listing the names otherwise.
Camera camera_preset(const std::string& name);
std::vector<std::string> camera_preset_names();

}  // namespace reconplan
