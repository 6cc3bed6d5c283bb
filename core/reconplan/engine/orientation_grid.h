#pragma once
// The discrete orientations the planner may choose (§4.3): yaw over the full circle and pitch
// over the gimbal range [min_pitch, max_pitch], both at `resolution_deg` or finer (the step is
// shrunk so that the grid closes exactly: 360° / num_yaw and (max − min) / (num_pitch − 1)).
#include <cmath>
#include <string>

#include "reconplan/engine/host_device.h"
#include "reconplan/util/error.h"

namespace reconplan {

struct OrientationGrid {
  int num_yaw = 1;
  int num_pitch = 1;
  double yaw_step_deg = 360.0;
  double pitch_step_deg = 0.0;
  double min_pitch_deg = -90.0;

  // Host and device (the cuda backend's search kernel walks the same grid).
  RECONPLAN_HD int wrap_yaw(int i) const { return ((i % num_yaw) + num_yaw) % num_yaw; }
  RECONPLAN_HD double yaw_deg(int i) const { return yaw_step_deg * wrap_yaw(i); }
  RECONPLAN_HD double pitch_deg(int j) const { return min_pitch_deg + pitch_step_deg * j; }
  /// Grid index of the nearest yaw (wrapped) and pitch (clamped).
  RECONPLAN_HD int nearest_yaw(double yaw_deg) const { return wrap_yaw(static_cast<int>(lround(yaw_deg / yaw_step_deg))); }
  RECONPLAN_HD int nearest_pitch(double pitch_deg) const {
    if (num_pitch == 1) return 0;
    const long j = lround((pitch_deg - min_pitch_deg) / pitch_step_deg);
    return static_cast<int>(j < 0 ? 0 : (j >= num_pitch ? num_pitch - 1 : j));
  }
  RECONPLAN_HD std::size_t size() const { return static_cast<std::size_t>(num_yaw) * num_pitch; }
};

/// Throws ConfigError naming the engine option at fault for an empty range or a bad resolution.
inline OrientationGrid make_orientation_grid(double min_pitch_deg, double max_pitch_deg, double resolution_deg) {
  if (!(resolution_deg > 0.0 && resolution_deg <= 90.0)) {
    throw ConfigError("engine.orientation_resolution_deg = " + std::to_string(resolution_deg) +
                      " must lie in (0, 90]");
  }
  if (!(min_pitch_deg >= -90.0 && max_pitch_deg <= 90.0 && min_pitch_deg <= max_pitch_deg)) {
    throw ConfigError("engine.min_pitch_deg / max_pitch_deg = " + std::to_string(min_pitch_deg) + " / " +
                      std::to_string(max_pitch_deg) + ": need -90 <= min_pitch_deg <= max_pitch_deg <= 90");
  }
  OrientationGrid g;
  g.num_yaw = static_cast<int>(std::ceil(360.0 / resolution_deg - 1e-9));
  g.yaw_step_deg = 360.0 / g.num_yaw;
  g.min_pitch_deg = min_pitch_deg;
  const double span = max_pitch_deg - min_pitch_deg;
  g.num_pitch = span > 0.0 ? static_cast<int>(std::ceil(span / resolution_deg - 1e-9)) + 1 : 1;
  g.pitch_step_deg = g.num_pitch > 1 ? span / (g.num_pitch - 1) : 0.0;
  return g;
}

}  // namespace reconplan
