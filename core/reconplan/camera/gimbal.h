#pragma once
// The camera's gimbal: the pitch range it can reach and how fast it tilts. Every pitch written
// into a mission is clamped to this range, and the flight-time model tilts it at this rate.
// Each camera preset has its gimbal (gimbal_preset); the camera section overrides single values.
#include <string>

namespace reconplan {

struct Gimbal {
  double min_pitch_deg = -90.0;  ///< nadir
  double max_pitch_deg = 30.0;   ///< DJI-like gimbals stop near +30°
  double rate_deg_s = 60.0;

  double clamp_pitch(double pitch_deg) const;
  /// Throws ConfigError naming the bad field (limits outside [-90, 90], min >= max, rate <= 0).
  void check() const;
};

/// The gimbal of a camera preset: "sony-nex7" (the paper's camera, on a generic DJI-like gimbal:
/// −90°..+30°, 60°/s) and "dji-phantom4pro" (−90°..+30°, 90°/s as DJI specifies). Throws
/// ConfigError for an unknown preset.
Gimbal gimbal_preset(const std::string& camera_preset);

}  // namespace reconplan
