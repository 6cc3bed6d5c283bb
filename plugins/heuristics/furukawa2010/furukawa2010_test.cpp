// furukawa2010: the CMVS Gaussian by hand, and its curve against Smith et al.'s w1·w3 (Fig. 4).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "../smith2018/smith2018_math.h"
#include "furukawa2010_math.h"
#include "reconplan/engine/heuristic.h"
#include "reconplan/plugin/plugin.h"

extern "C" const reconplan::PluginManifest* reconplan_plugin_entry();

namespace reconplan {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

furukawa2010::Params default_params() {
  return furukawa2010::make_params(20 * kDeg, 5 * kDeg, 15 * kDeg, 50.0f);
}

TEST(Furukawa2010, ContributionMatchesHandComputedValues) {
  const auto p = default_params();
  struct Case { double alpha_deg, d, cos_theta, expected; };
  const Case cases[] = {{20, 10, 0.8, 0.64},
                        {5, 30, 0.9, 0.003999238753767235},
                        {45, 40, 0.5, 0.024935220877729605},
                        {11.25, 0, 1.0, 0.2162651668298873},
                        {90, 25, 0.3, 2.7996703670280857e-06},
                        {30, 60, 1.0, 0.0}};
  for (const Case& c : cases) {
    EXPECT_NEAR(furukawa2010::contribution(static_cast<float>(c.alpha_deg * kDeg), static_cast<float>(c.d),
                                           static_cast<float>(c.cos_theta), p),
                c.expected, 2e-6)
        << "alpha " << c.alpha_deg;
  }
  // One σ from the peak on each side: exp(−1/2).
  EXPECT_NEAR(furukawa2010::parallax_weight(15 * kDeg, p), std::exp(-0.5), 1e-5);
  EXPECT_NEAR(furukawa2010::parallax_weight(35 * kDeg, p), std::exp(-0.5), 1e-5);
}

TEST(Furukawa2010, PluginUsesItsParameters) {
  const PluginManifest* m = reconplan_plugin_entry();
  EXPECT_STREQ(m->name, "furukawa2010");
  ParameterSet params = default_parameters(m->schema(), "heuristic 'furukawa2010'");
  params.set("peak_deg", 30.0, SourceLocation{"test", 1, 1}, true);
  std::unique_ptr<Heuristic> h(static_cast<Heuristic*>(m->create(params)));
  h->setup(Camera{});
  // Rays at ±15° in the x-z plane: α = 30° (the peak), θ = 15°, d = 10.
  const float s = static_cast<float>(std::sin(15 * kDeg));
  const ObservationRay a{s, 0, 10, 0}, b{-s, 0, 10, 1};
  EXPECT_NEAR(h->pair_contribution(a, b), 1.0 * (1 - 10.0 / 50) * std::cos(15 * kDeg), 1e-5);
}

// Fig. 4: Smith et al.'s w1·w3 is very similar to Furukawa's curve.
TEST(Furukawa2010, CurveResemblesSmithParallaxWeighting) {
  const smith2018::Params sp;
  const auto fp = default_params();
  auto smith = [&](double deg) { return smith2018::w1(deg * kDeg, sp) * smith2018::w3(deg * kDeg, sp); };
  auto furukawa = [&](double deg) { return furukawa2010::parallax_weight(deg * kDeg, fp); };
  double smith_peak = 0, smith_max = 0, furukawa_peak = 0, furukawa_max = 0;
  for (double deg = 0; deg <= 90; deg += 0.05) {
    if (smith(deg) > smith_max) smith_max = smith(deg), smith_peak = deg;
    if (furukawa(deg) > furukawa_max) furukawa_max = furukawa(deg), furukawa_peak = deg;
  }
  EXPECT_NEAR(furukawa_peak, 20.0, 0.1);
  EXPECT_NEAR(smith_peak, furukawa_peak, 3.0);
  // Same shape: both near zero without parallax, unimodal, half maxima close, small difference.
  EXPECT_LT(smith(0) / smith_max, 0.01);
  EXPECT_LT(furukawa(0), 0.01);
  auto half_points = [](auto f, double peak_value, double& lo, double& hi) {
    lo = hi = -1;
    for (double deg = 0; deg <= 90; deg += 0.05) {
      if (lo < 0 && f(deg) >= peak_value / 2) lo = deg;
      if (lo >= 0 && hi < 0 && f(deg) < peak_value / 2) hi = deg;
    }
  };
  double slo, shi, flo, fhi;
  half_points(smith, smith_max, slo, shi);
  half_points(furukawa, furukawa_max, flo, fhi);
  EXPECT_NEAR(slo, flo, 4.0);
  EXPECT_NEAR(shi, fhi, 9.0);
  double max_difference = 0;
  for (double deg = 0; deg <= 90; deg += 0.5) {
    max_difference = std::max(max_difference, std::abs(smith(deg) / smith_max - furukawa(deg)));
    if (deg > 0 && deg <= smith_peak) {
      EXPECT_GE(smith(deg), smith(deg - 0.5));
    }
    if (deg > furukawa_peak + 0.5) {
      EXPECT_LE(furukawa(deg), furukawa(deg - 0.5));
    }
  }
  EXPECT_LT(max_difference, 0.4);
}

}  // namespace
}  // namespace reconplan
