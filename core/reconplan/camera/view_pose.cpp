#include "reconplan/camera/view_pose.h"

#include <cmath>
#include <numbers>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace

Vec3d ViewPose::forward() const {
  const double yaw = yaw_deg * kDegToRad, pitch = pitch_deg * kDegToRad;
  // Yaw turns clockwise from north (+y) towards east (+x); pitch lifts the axis out of the ground.
  return {std::cos(pitch) * std::sin(yaw), std::cos(pitch) * std::cos(yaw), std::sin(pitch)};
}

Vec3d ViewPose::right() const {
  // Taken from yaw alone so that it stays defined at nadir and zenith (roll is 0).
  const double yaw = yaw_deg * kDegToRad;
  return {std::cos(yaw), -std::sin(yaw), 0.0};
}

Vec3d ViewPose::down() const {
  // Right-handed camera frame: right × down = forward, hence down = forward × right.
  return forward().cross(right());
}

Eigen::Isometry3d ViewPose::cam_from_world() const {
  Eigen::Matrix3d rotation;
  rotation.row(0) = right().transpose();
  rotation.row(1) = down().transpose();
  rotation.row(2) = forward().transpose();
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  transform.translation() = -rotation * position;
  return transform;
}

Eigen::Isometry3d ViewPose::world_from_cam() const { return cam_from_world().inverse(); }

ViewPose look_along(const Vec3d& position, const Vec3d& direction, double fallback_yaw_deg) {
  const double length = direction.norm();
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw Error("look_along: the viewing direction must be a finite non-zero vector");
  }
  const double horizontal = std::hypot(direction.x(), direction.y());
  ViewPose pose;
  pose.position = position;
  pose.pitch_deg = std::atan2(direction.z(), horizontal) * kRadToDeg;
  // Below ~1e-9 rad from vertical the heading is numerical noise: keep the caller's yaw instead.
  pose.yaw_deg = horizontal > 1e-9 * length
                     ? wrap_yaw_deg(std::atan2(direction.x(), direction.y()) * kRadToDeg)
                     : wrap_yaw_deg(fallback_yaw_deg);
  return pose;
}

double wrap_yaw_deg(double yaw_deg) {
  double wrapped = std::fmod(yaw_deg, 360.0);
  if (wrapped < 0.0) wrapped += 360.0;
  // fmod of a tiny negative number plus 360 can round to exactly 360.
  if (wrapped >= 360.0) wrapped = 0.0;
  return wrapped;
}

}  // namespace reconplan
