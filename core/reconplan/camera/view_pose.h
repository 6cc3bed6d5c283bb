#pragma once
// The 5D view pose and its conventions (documented in docs/conventions.md):
//  - position: local ENU metres (x east, y north, z up)
//  - yaw_deg: heading of the optical axis, degrees clockwise from north (0 = north, 90 = east)
//  - pitch_deg: elevation of the optical axis, degrees (0 = horizon, -90 = nadir, +90 = zenith)
//  - roll is always 0: the image x axis stays horizontal.
// The camera frame follows COLMAP/OpenCV: x right, y down, z forward (the optical axis).
#include "reconplan/geometry/types.h"

namespace reconplan {

struct ViewPose {
  Vec3d position = Vec3d::Zero();
  double yaw_deg = 0.0;
  double pitch_deg = -90.0;

  /// Unit optical axis in world coordinates.
  Vec3d forward() const;
  /// Unit image x axis (right) in world coordinates; horizontal because roll is 0.
  Vec3d right() const;
  /// Unit image y axis (down) in world coordinates.
  Vec3d down() const;
  /// World → camera rigid transform (x_cam = R · x_world + t).
  Eigen::Isometry3d cam_from_world() const;
  Eigen::Isometry3d world_from_cam() const;
};

/// The pose looking along `direction` (need not be unit) from `position`. Yaw is taken from the
/// horizontal part of the direction; for (near) vertical directions `fallback_yaw_deg` is used.
ViewPose look_along(const Vec3d& position, const Vec3d& direction, double fallback_yaw_deg = 0.0);
/// Wraps yaw into [0, 360).
double wrap_yaw_deg(double yaw_deg);

}  // namespace reconplan
