#include "reconplan/camera/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

TEST(Camera, Nex7FieldOfViewAgainstHandComputedValues) {
  const Camera nex7 = camera_preset("sony-nex7");
  EXPECT_EQ(nex7.width_px, 6000);
  EXPECT_EQ(nex7.height_px, 4000);
  EXPECT_DOUBLE_EQ(nex7.sensor_width_mm, 23.5);
  EXPECT_DOUBLE_EQ(nex7.sensor_height_mm, 15.6);
  EXPECT_DOUBLE_EQ(nex7.focal_length_mm, 30.0);
  // 2·atan(23.5 / 60) = 0.746604 rad = 42.78°, 2·atan(15.6 / 60) = 0.508736 rad = 29.15°.
  EXPECT_NEAR(nex7.horizontal_fov_rad(), 2.0 * std::atan(23.5 / 60.0), 1e-12);
  EXPECT_NEAR(nex7.horizontal_fov_rad(), 0.746604, 1e-6);
  EXPECT_NEAR(nex7.vertical_fov_rad(), 0.508736, 1e-6);
  // 30 mm · 6000 px / 23.5 mm = 7659.574 px.
  EXPECT_NEAR(nex7.focal_length_px(), 7659.574468, 1e-6);
}

TEST(Camera, GroundSampleDistanceAndItsInverse) {
  const Camera nex7 = camera_preset("sony-nex7");
  // At 25 m: 25 · 23.5 / (30 · 6000) m = 3.264 mm per pixel.
  EXPECT_NEAR(nex7.gsd_at_distance(25.0), 25.0 * 23.5 / (30.0 * 6000.0), 1e-15);
  EXPECT_NEAR(nex7.gsd_at_distance(25.0), 0.0032639, 1e-7);
  EXPECT_NEAR(nex7.distance_for_gsd(nex7.gsd_at_distance(25.0)), 25.0, 1e-12);
  EXPECT_NEAR(nex7.distance_for_gsd(0.01), 76.59574, 1e-5);  // 1 cm/px at 76.6 m
  // Footprint at 25 m: 25 · 23.5 / 30 = 19.583 m by 25 · 15.6 / 30 = 13 m, i.e. gsd · pixels.
  EXPECT_NEAR(nex7.footprint_width_m(25.0), 19.583333, 1e-6);
  EXPECT_NEAR(nex7.footprint_height_m(25.0), 13.0, 1e-12);
  EXPECT_NEAR(nex7.footprint_width_m(25.0), nex7.gsd_at_distance(25.0) * nex7.width_px, 1e-9);
}

TEST(Camera, PhantomPresetAndPresetNames) {
  const Camera p4 = camera_preset("dji-phantom4pro");
  EXPECT_EQ(p4.width_px, 5472);
  EXPECT_EQ(p4.height_px, 3648);
  // 2·atan(13.2 / 17.6) = 2·atan(0.75) = 73.74°.
  EXPECT_NEAR(p4.horizontal_fov_rad() * 180.0 / M_PI, 73.7398, 1e-4);
  EXPECT_NEAR(p4.gsd_at_distance(100.0), 100.0 * 13.2 / (8.8 * 5472), 1e-15);  // 2.74 cm
  const auto names = camera_preset_names();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "sony-nex7");
  EXPECT_EQ(names[1], "dji-phantom4pro");
  for (const auto& name : names) EXPECT_NO_THROW(camera_preset(name).check());
}

TEST(Camera, UnknownPresetListsTheAvailableOnes) {
  try {
    camera_preset("nex-7");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown camera preset 'nex-7'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("sony-nex7, dji-phantom4pro"), std::string::npos);
  }
}

TEST(Camera, CheckNamesTheBadField) {
  Camera camera;
  camera.focal_length_mm = 0.0;
  try {
    camera.check();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("focal_length_mm must be a positive"), std::string::npos);
  }
  camera = Camera{};
  camera.height_px = -4;
  EXPECT_THROW(camera.check(), ConfigError);
  camera = Camera{};
  camera.sensor_width_mm = std::nan("");
  EXPECT_THROW(camera.check(), ConfigError);
  EXPECT_NO_THROW(Camera{}.check());
}

}  // namespace
}  // namespace reconplan
