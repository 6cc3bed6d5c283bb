#pragma once
// Basic geometric types. Coordinates are local ENU metres (x east, y north, z up); see
// docs/conventions.md. Geometry that is stored in bulk (meshes, samples) is float; poses and
// geometric algorithms that accumulate (airspace, trajectories) use double.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace reconplan {

using Vec3f = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
using Vec2d = Eigen::Vector2d;
using Vec3i = Eigen::Vector3i;
using Box3d = Eigen::AlignedBox3d;
using Box3f = Eigen::AlignedBox3f;

}  // namespace reconplan
