#pragma once
// The visibility frustum of a view: a direction in camera coordinates (x right, y down, z forward)
// lies inside if it is in front of the camera and within the field of view reduced by a margin.
// The margin (EngineOptions::fov_margin_deg, §4.3) reduces each full field-of-view angle, so each
// half angle shrinks by half the margin.
#include <cmath>

#include "reconplan/camera/camera.h"
#include "reconplan/camera/view_pose.h"
#include "reconplan/engine/host_device.h"
#include "reconplan/util/error.h"

namespace reconplan {

struct FrustumShape {
  float tan_half_width = 0.0f;   ///< tan of half the (reduced) horizontal field of view
  float tan_half_height = 0.0f;  ///< tan of half the (reduced) vertical field of view
};

/// True if the camera-frame direction (x, y, z) (need not be unit) lies inside the frustum.
RECONPLAN_HD bool in_frustum(float x, float y, float z, FrustumShape f) {
  // `&`, not `&&`: no branches, so that loops over many directions vectorize (same result).
  return (z > 0.0f) & (fabsf(x) <= z * f.tan_half_width) & (fabsf(y) <= z * f.tan_half_height);
}

/// The frustum of `camera` with both field-of-view angles reduced by `margin_deg`. Throws
/// ConfigError if the margin leaves no field of view.
inline FrustumShape frustum_shape(const Camera& camera, double margin_deg) {
  const double margin = margin_deg * (3.14159265358979323846 / 180.0);
  const double w = camera.horizontal_fov_rad() - margin, h = camera.vertical_fov_rad() - margin;
  if (!(margin_deg >= 0.0) || w <= 0.0 || h <= 0.0) {
    throw ConfigError("engine.fov_margin_deg = " + std::to_string(margin_deg) +
                      " must be >= 0 and smaller than both fields of view of camera '" + camera.name + "'");
  }
  return {static_cast<float>(std::tan(w / 2.0)), static_cast<float>(std::tan(h / 2.0))};
}

/// Half the diagonal field of view (rad): every direction inside the frustum is within this angle
/// of the optical axis.
inline double frustum_half_diagonal_rad(FrustumShape f) {
  return std::atan(std::sqrt(double(f.tan_half_width) * f.tan_half_width + double(f.tan_half_height) * f.tan_half_height));
}

/// Rows of the camera-from-world rotation in float, for fast per-sample transforms.
struct CameraRotation {
  float right[3], down[3], forward[3];
  RECONPLAN_HD void apply(float vx, float vy, float vz, float* x, float* y, float* z) const {
    *x = right[0] * vx + right[1] * vy + right[2] * vz;
    *y = down[0] * vx + down[1] * vy + down[2] * vz;
    *z = forward[0] * vx + forward[1] * vy + forward[2] * vz;
  }
};

inline CameraRotation camera_rotation(const ViewPose& pose) {
  const Vec3d r = pose.right(), d = pose.down(), f = pose.forward();
  CameraRotation c;
  for (int i = 0; i < 3; ++i) {
    c.right[i] = static_cast<float>(r[i]);
    c.down[i] = static_cast<float>(d[i]);
    c.forward[i] = static_cast<float>(f[i]);
  }
  return c;
}

}  // namespace reconplan
