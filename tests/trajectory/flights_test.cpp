#include <cmath>

#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/trajectory/flights.h"
#include "reconplan/trajectory/trajectory_options.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

FlightTimeModel generic_model() {
  FlightOptions options;  // generic vehicle: 5 m/s, 3 up, 2 down, 60 deg/s; gimbal 60 deg/s
  options.image_interval_s = 2.0;
  options.waypoint_hold_s = 1.0;
  return FlightTimeModel::from(options);
}

TEST(FlightTimeModel, VehicleModelFliesClimbsDescendsAndTurnsAtTheirOwnSpeeds) {
  const FlightTimeModel m = generic_model();
  EXPECT_DOUBLE_EQ(m.segment_s(Vec3d(0, 0, 10), Vec3d(30, 40, 10)), 10.0);  // 50 m level at 5 m/s
  EXPECT_DOUBLE_EQ(m.segment_s(Vec3d(0, 0, 0), Vec3d(0, 0, 30)), 10.0);    // 30 m up at 3 m/s
  EXPECT_DOUBLE_EQ(m.segment_s(Vec3d(0, 0, 30), Vec3d(0, 0, 0)), 15.0);    // 30 m down at 2 m/s
  // Horizontal and vertical limits apply at once: the slower one sets the time.
  EXPECT_DOUBLE_EQ(m.segment_s(Vec3d(0, 0, 0), Vec3d(10, 0, 30)), 10.0);
  EXPECT_DOUBLE_EQ(m.segment_s(Vec3d(0, 0, 0), Vec3d(100, 0, 30)), 20.0);
  // A short leg with a large turn is bounded by the yaw rate, one with a large tilt by the gimbal.
  EXPECT_DOUBLE_EQ(m.segment_s(Vec3d(0, 0, 0), Vec3d(1, 0, 0), 120.0, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(m.segment_s(Vec3d(0, 0, 0), Vec3d(1, 0, 0), 0.0, -90.0), 1.5);
}

TEST(FlightTimeModel, ViewHoldsCoverSettleTurnTiltAndTheImageInterval) {
  const FlightTimeModel m = generic_model();
  const ViewHold still = m.view_hold(0.0, 0.0);
  EXPECT_DOUBLE_EQ(still.hold_s, 2.0);  // settle 1 + margin 1
  const ViewHold turn = m.view_hold(90.0, 30.0);
  EXPECT_DOUBLE_EQ(turn.turn_s, 1.5);
  EXPECT_DOUBLE_EQ(turn.tilt_s, 0.5);
  EXPECT_DOUBLE_EQ(turn.hold_s, 4.0);  // ceil(1 + 1.5 + 0.5 + 1)
  FlightTimeModel slow_camera = m;
  slow_camera.image_interval_s = 6.0;
  EXPECT_DOUBLE_EQ(slow_camera.view_hold(0.0, 0.0).hold_s, 6.0);
  for (double t : {0.0, 17.0, 45.0, 133.0, 180.0}) {
    const ViewHold h = m.view_hold(t, t / 3);
    EXPECT_EQ(h.hold_s, std::floor(h.hold_s)) << "whole seconds (ArduCopter truncates)";
    EXPECT_GE(h.hold_s, m.settle_s + t / 60.0 + t / 3 / 60.0 + kCommandMarginS - 1e-9);
  }
}

TEST(FlightTimeModel, T1IsThePapersModel) {
  FlightOptions options;
  options.time_model = TimeModel::T1;
  options.waypoint_hold_s = 0.0;
  const FlightTimeModel model = FlightTimeModel::from(options);
  EXPECT_DOUBLE_EQ(model.t1_photo_leg_s(4.0), 2.0);   // short leg: the image interval bounds it
  EXPECT_DOUBLE_EQ(model.t1_photo_leg_s(25.0), 5.0);  // long leg: the maximum speed bounds it
  EXPECT_DOUBLE_EQ(model.t1_transit_s(50.0), 10.0);
  EXPECT_DOUBLE_EQ(model.t1_flight_s(50.0, {4.0, 25.0}, 100.0), 10.0 + 2.0 + 5.0 + 20.0);
  // Vertical travel at the maximum speed, as in the paper.
  EXPECT_DOUBLE_EQ(model.segment_s(Vec3d(0, 0, 0), Vec3d(0, 0, 30)), 6.0);
}

TEST(FlightSplit, EveryFlightFitsTheBatteryAndAllViewsAreFlown) {
  const std::size_t n = 200;
  std::vector<double> legs(n - 1);
  for (std::size_t i = 0; i < legs.size(); ++i) legs[i] = 3.0 + double(i % 7) * 1.5;
  auto out = [](std::size_t i) { return 20.0 + double(i % 13) * 3.0; };
  auto back = [](std::size_t i) { return 25.0 + double(i % 11) * 4.0; };
  const double budget = 180.0;
  const auto ranges = split_into_flights(n, legs, out, back, budget);
  ASSERT_GT(ranges.size(), 1u);
  auto flight_s = [&](std::size_t first, std::size_t last) {
    double t = out(first) + back(last - 1);
    for (std::size_t i = first; i + 1 < last; ++i) t += legs[i];
    return t;
  };
  std::size_t expected_first = 0;
  for (const auto& [first, last] : ranges) {
    EXPECT_EQ(first, expected_first);
    ASSERT_GT(last, first);
    EXPECT_LE(flight_s(first, last), budget);
    if (last < n) EXPECT_GT(flight_s(first, last + 1), budget);  // greedy: the next view would not fit
    expected_first = last;
  }
  EXPECT_EQ(expected_first, n);
}

TEST(FlightSplit, AViewOutOfBatteryRangeIsAClearError) {
  auto out = [](std::size_t i) { return i == 2 ? 400.0 : 10.0; };
  try {
    split_into_flights(4, {5, 400, 400}, out, out, 480.0, [](std::size_t i) { return "view " + std::to_string(i); });
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("view 2"), std::string::npos) << what;
    EXPECT_NE(what.find("battery"), std::string::npos) << what;
  }
}

TEST(FlightOptions, ParsesTheSectionAndRejectsBadValues) {
  auto node = parse_yaml_string("max_flight_time_s: 300\nimage_interval_s: 1.5\nhome: [1, 2, 3]\n", "flights.yaml");
  FlightOptions o = FlightOptions::from_config(node);
  EXPECT_DOUBLE_EQ(o.max_flight_time_s, 300.0);
  EXPECT_DOUBLE_EQ(o.image_interval_s, 1.5);
  EXPECT_EQ(o.vehicle.name, "generic");
  EXPECT_DOUBLE_EQ(o.vehicle.horizontal_speed_mps, 5.0);
  EXPECT_DOUBLE_EQ(o.vehicle.climb_speed_mps, 3.0);
  EXPECT_DOUBLE_EQ(o.vehicle.descent_speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(o.vehicle.yaw_rate_deg_s, 60.0);
  EXPECT_EQ(o.time_model, TimeModel::Vehicle);
  ASSERT_TRUE(o.home.has_value());
  EXPECT_EQ(*o.home, Vec3d(1, 2, 3));
  EXPECT_FALSE(FlightOptions::from_config(parse_yaml_string("home: auto\n", "f.yaml")).home.has_value());
  EXPECT_FALSE(FlightOptions::from_config(ConfigNode{}).home.has_value());
  // A preset, with one value overridden; the paper's model.
  o = FlightOptions::from_config(parse_yaml_string("vehicle: px4\nclimb_speed_mps: 2\ntime_model: t1\n", "f.yaml"));
  EXPECT_EQ(o.vehicle.name, "px4");
  EXPECT_DOUBLE_EQ(o.vehicle.climb_speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(o.vehicle.descent_speed_mps, 1.5);
  EXPECT_DOUBLE_EQ(o.vehicle.yaw_rate_deg_s, 45.0);
  EXPECT_EQ(o.time_model, TimeModel::T1);
  // Errors name the file, line and key, and the allowed range.
  auto expect_error = [](const std::string& yaml, const std::vector<std::string>& words) {
    try {
      FlightOptions::from_config(parse_yaml_string(yaml, "f.yaml"));
      ADD_FAILURE() << "expected ConfigError for " << yaml;
    } catch (const ConfigError& e) {
      for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  expect_error("home: [1, 2]\n", {"f.yaml:1"});
  expect_error("\nclimb_speed_mps: 0\n", {"f.yaml:2", "climb_speed_mps", "0.1"});
  expect_error("descent_speed_mps: 50\n", {"f.yaml:1", "descent_speed_mps", "20"});
  expect_error("yaw_rate_deg_s: -5\n", {"yaw_rate_deg_s"});
  expect_error("acceptance_radius_m: 0\n", {"acceptance_radius_m"});
  expect_error("vehicle: dji\n", {"f.yaml:1", "vehicle", "generic"});
  expect_error("time_model: t2\n", {"time_model", "t1"});
  expect_error("max_speed_mps: -1\n", {"max_speed_mps"});
  expect_error("max_flight_tim_s: 100\n", {"max_flight_time_s"});
  EXPECT_THROW(TrajectoryOptions::from_config(parse_yaml_string("sample_spacing_m: 0\n", "t.yaml")), ConfigError);
  EXPECT_DOUBLE_EQ(TrajectoryOptions::from_config(ConfigNode{}).sample_spacing_m, 0.5);
}

}  // namespace
}  // namespace reconplan
