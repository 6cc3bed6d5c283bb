#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/trajectory/flights.h"
#include "reconplan/trajectory/trajectory_options.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

TEST(FlightTimeModel, IsThePapersT1Model) {
  const FlightTimeModel model{2.0, 5.0, 0.0};
  EXPECT_DOUBLE_EQ(model.photo_leg_s(4.0), 2.0);    // short leg: the image interval bounds it
  EXPECT_DOUBLE_EQ(model.photo_leg_s(25.0), 5.0);   // long leg: the maximum speed bounds it
  EXPECT_DOUBLE_EQ(model.transit_s(50.0), 10.0);
  EXPECT_DOUBLE_EQ(model.flight_s(50.0, {4.0, 25.0}, 100.0), 10.0 + 2.0 + 5.0 + 20.0);
  const FlightTimeModel hold{2.0, 5.0, 1.5};
  EXPECT_DOUBLE_EQ(hold.flight_s(50.0, {4.0}, 50.0), 10.0 + 1.5 + 3.5 + 10.0);
}

TEST(FlightSplit, EveryFlightFitsTheBatteryAndAllViewsAreFlown) {
  const FlightTimeModel model{2.0, 5.0, 0.0};
  const std::size_t n = 200;
  std::vector<double> legs(n - 1);
  for (std::size_t i = 0; i < legs.size(); ++i) legs[i] = 3.0 + double(i % 7) * 4.0;
  auto out = [](std::size_t i) { return 20.0 + double(i % 13) * 10.0; };
  const double budget = 180.0;
  const auto ranges = split_into_flights(n, legs, out, out, model, budget);
  ASSERT_GT(ranges.size(), 1u);
  std::size_t expected_first = 0;
  for (const auto& [first, last] : ranges) {
    EXPECT_EQ(first, expected_first);
    ASSERT_GT(last, first);
    const std::vector<double> inner(legs.begin() + first, legs.begin() + last - 1);
    EXPECT_LE(model.flight_s(out(first), inner, out(last - 1)), budget);
    // Greedy: the next view would not have fitted.
    if (last < n) {
      const std::vector<double> longer(legs.begin() + first, legs.begin() + last);
      EXPECT_GT(model.flight_s(out(first), longer, out(last)), budget);
    }
    expected_first = last;
  }
  EXPECT_EQ(expected_first, n);
}

TEST(FlightSplit, AViewOutOfBatteryRangeIsAClearError) {
  const FlightTimeModel model{2.0, 5.0, 0.0};
  auto out = [](std::size_t i) { return i == 2 ? 2000.0 : 10.0; };
  try {
    // View 2 is 2 km away from home and from the other views.
    split_into_flights(4, {5, 1995, 1995}, out, out, model, 480.0, [](std::size_t i) { return "view " + std::to_string(i); });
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
  EXPECT_DOUBLE_EQ(o.max_speed_mps, 5.0);
  ASSERT_TRUE(o.home.has_value());
  EXPECT_EQ(*o.home, Vec3d(1, 2, 3));
  EXPECT_FALSE(FlightOptions::from_config(parse_yaml_string("home: auto\n", "f.yaml")).home.has_value());
  EXPECT_FALSE(FlightOptions::from_config(ConfigNode{}).home.has_value());
  try {
    FlightOptions::from_config(parse_yaml_string("home: [1, 2]\n", "f.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml:1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FlightOptions::from_config(parse_yaml_string("max_speed_mps: -1\n", "f.yaml")), ConfigError);
  EXPECT_THROW(FlightOptions::from_config(parse_yaml_string("max_flight_tim_s: 100\n", "f.yaml")), ConfigError);
  EXPECT_THROW(TrajectoryOptions::from_config(parse_yaml_string("sample_spacing_m: 0\n", "t.yaml")), ConfigError);
  EXPECT_DOUBLE_EQ(TrajectoryOptions::from_config(ConfigNode{}).sample_spacing_m, 0.5);
}

}  // namespace
}  // namespace reconplan
