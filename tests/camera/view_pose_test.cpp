#include "reconplan/camera/view_pose.h"

#include <gtest/gtest.h>

#include <cmath>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

constexpr double kTol = 1e-12;

void expect_vec(const Vec3d& actual, const Vec3d& expected) {
  EXPECT_LT((actual - expected).norm(), kTol) << "got " << actual.transpose() << ", expected "
                                               << expected.transpose();
}

ViewPose pose(double x, double y, double z, double yaw, double pitch) {
  ViewPose p;
  p.position = Vec3d(x, y, z);
  p.yaw_deg = yaw;
  p.pitch_deg = pitch;
  return p;
}

TEST(ViewPose, NadirYawZeroLooksDownWithImageTopNorth) {
  const ViewPose nadir = pose(0, 0, 50, 0, -90);
  expect_vec(nadir.forward(), Vec3d(0, 0, -1));
  expect_vec(nadir.right(), Vec3d(1, 0, 0));
  expect_vec(nadir.down(), Vec3d(0, -1, 0));  // image rows run south: north is up in the image
}

TEST(ViewPose, YawIsClockwiseFromNorth) {
  expect_vec(pose(0, 0, 0, 0, 0).forward(), Vec3d(0, 1, 0));    // north
  expect_vec(pose(0, 0, 0, 90, 0).forward(), Vec3d(1, 0, 0));   // east
  expect_vec(pose(0, 0, 0, 180, 0).forward(), Vec3d(0, -1, 0)); // south
  expect_vec(pose(0, 0, 0, 270, 0).forward(), Vec3d(-1, 0, 0)); // west
  expect_vec(pose(0, 0, 0, 90, 0).right(), Vec3d(0, -1, 0));    // facing east, right is south
  expect_vec(pose(0, 0, 0, 90, 0).down(), Vec3d(0, 0, -1));
  expect_vec(pose(0, 0, 0, 0, 90).forward(), Vec3d(0, 0, 1));   // zenith
}

TEST(ViewPose, WorkedExampleOfTheConventionsDoc) {
  // docs/conventions.md: yaw 90, pitch -45 looks east and 45° down.
  const ViewPose p = pose(0, 0, 0, 90, -45);
  const double h = std::sqrt(0.5);
  expect_vec(p.forward(), Vec3d(h, 0, -h));
  expect_vec(p.right(), Vec3d(0, -1, 0));
  expect_vec(p.down(), Vec3d(-h, 0, -h));
}

TEST(ViewPose, FrameIsRightHandedAndOrthonormal) {
  for (double yaw : {0.0, 37.0, 123.0, 271.0}) {
    for (double pitch : {-90.0, -60.0, -10.0, 0.0, 30.0}) {
      const ViewPose p = pose(1, 2, 3, yaw, pitch);
      const Eigen::Matrix3d r = p.cam_from_world().linear();
      EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      expect_vec(p.right().cross(p.down()), p.forward());
      EXPECT_NEAR(p.right().z(), 0.0, kTol);  // roll 0: image x stays horizontal
    }
  }
}

TEST(ViewPose, CamFromWorldMapsPositionToOriginAndFrontToPlusZ) {
  const ViewPose p = pose(10, -5, 30, 90, -45);
  const Eigen::Isometry3d cam_from_world = p.cam_from_world();
  expect_vec(cam_from_world * p.position, Vec3d::Zero());
  expect_vec(cam_from_world * (p.position + 7.0 * p.forward()), Vec3d(0, 0, 7));
  expect_vec(cam_from_world * (p.position + 2.0 * p.right()), Vec3d(2, 0, 0));
  expect_vec(cam_from_world * (p.position + 3.0 * p.down()), Vec3d(0, 3, 0));
  // The ground point 30 m east of the camera's foot lies on the optical axis (pitch -45).
  const Vec3d ground(40, -5, 0);
  const Vec3d in_camera = cam_from_world * ground;
  EXPECT_NEAR(in_camera.x(), 0.0, 1e-9);
  EXPECT_NEAR(in_camera.y(), 0.0, 1e-9);
  EXPECT_NEAR(in_camera.z(), 30.0 * std::sqrt(2.0), 1e-9);
  // A point north of that ground point is left in the image (negative x) for a camera facing east.
  EXPECT_LT((cam_from_world * Vec3d(40, 0, 0)).x(), 0.0);
  const Eigen::Isometry3d roundtrip = p.world_from_cam() * cam_from_world;
  EXPECT_LT((roundtrip.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
}

TEST(ViewPose, LookAlongInvertsForward) {
  for (double yaw : {0.0, 45.0, 135.5, 300.0}) {
    for (double pitch : {-80.0, -30.0, 0.0, 20.0}) {
      const ViewPose p = pose(1, 2, 3, yaw, pitch);
      const ViewPose q = look_along(p.position, 5.0 * p.forward());
      EXPECT_NEAR(q.yaw_deg, yaw, 1e-9);
      EXPECT_NEAR(q.pitch_deg, pitch, 1e-9);
      EXPECT_EQ(q.position, p.position);
    }
  }
  const ViewPose down = look_along(Vec3d::Zero(), Vec3d(0, 0, -2), 33.0);
  EXPECT_NEAR(down.pitch_deg, -90.0, 1e-12);
  EXPECT_NEAR(down.yaw_deg, 33.0, 1e-12);  // vertical: the fallback yaw
  EXPECT_NEAR(look_along(Vec3d::Zero(), Vec3d(-1, 0, 0)).yaw_deg, 270.0, 1e-12);
  EXPECT_THROW(look_along(Vec3d::Zero(), Vec3d::Zero()), Error);
}

TEST(ViewPose, WrapYaw) {
  EXPECT_DOUBLE_EQ(wrap_yaw_deg(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_yaw_deg(360.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_yaw_deg(-90.0), 270.0);
  EXPECT_DOUBLE_EQ(wrap_yaw_deg(725.0), 5.0);
  EXPECT_LT(wrap_yaw_deg(-1e-17), 360.0);
  EXPECT_GE(wrap_yaw_deg(-1e-17), 0.0);
}

}  // namespace
}  // namespace reconplan
