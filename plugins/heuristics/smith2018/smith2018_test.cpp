// smith2018: values against the paper's formulas evaluated by hand (Python, double precision),
// the loops of h and ray gains, and the d_max parameters.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "reconplan/engine/heuristic.h"
#include "reconplan/plugin/plugin.h"
#include "reconplan/util/error.h"
#include "smith2018_math.h"

extern "C" const reconplan::PluginManifest* reconplan_plugin_entry();

namespace reconplan {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::unique_ptr<Heuristic> make(const std::vector<std::pair<std::string, ParamValue>>& values = {}) {
  const PluginManifest* m = reconplan_plugin_entry();
  ParameterSet params = default_parameters(m->schema(), "heuristic 'smith2018'");
  for (const auto& [name, value] : values) params.set(name, value, SourceLocation{"test", 1, 1}, true);
  std::unique_ptr<Heuristic> h(static_cast<Heuristic*>(m->create(params)));
  h->setup(Camera{});
  return h;
}

// A local-frame ray at polar angle theta (from the normal) and azimuth phi.
ObservationRay ray(double theta_deg, double phi_deg, float distance, std::uint32_t view) {
  const double t = theta_deg * kDeg, p = phi_deg * kDeg;
  return {static_cast<float>(std::sin(t) * std::cos(p)), static_cast<float>(std::sin(t) * std::sin(p)), distance, view};
}

TEST(Smith2018, ManifestNamesTheHeuristic) {
  const PluginManifest* m = reconplan_plugin_entry();
  EXPECT_STREQ(m->kind, "heuristic");
  EXPECT_STREQ(m->name, "smith2018");
}

TEST(Smith2018, ContributionMatchesHandComputedValues) {
  const smith2018::Params p;  // k1 = 32, α1 = π/16, k3 = 8, α3 = π/4, d_max = 50
  struct Case { double alpha_deg, d, cos_theta, expected; };
  const Case cases[] = {{20, 10, 0.8, 0.616418675895405},
                        {5, 30, 0.9, 0.010608690486485729},
                        {45, 40, 0.5, 0.04999999967437938},
                        {11.25, 0, 1.0, 0.4955483450018097},
                        {90, 25, 0.3, 0.00027959428344375147},
                        {30, 50, 1.0, 0.0},
                        {30, 70, 1.0, 0.0}};
  for (const Case& c : cases) {
    EXPECT_NEAR(smith2018::contribution(static_cast<float>(c.alpha_deg * kDeg), static_cast<float>(c.d),
                                        static_cast<float>(c.cos_theta), p),
                c.expected, 2e-6)
        << "alpha " << c.alpha_deg << " d " << c.d;
  }
  // The constraints the paper fixes the parameters by: w1(0) ≈ 0, w3(0) ≈ 1.
  EXPECT_LT(smith2018::w1(0.0f, p), 0.002f);
  EXPECT_GT(smith2018::w3(0.0f, p), 0.997f);
}

TEST(Smith2018, PairFunctionReadsGeometryFromRays) {
  const auto h = make();
  // Both in the x-z plane at 10° and 30° from the normal: α = 20°, θ = 30°, d = 10.
  const ObservationRay a = ray(10, 0, 8.0f, 0), b = ray(30, 0, 10.0f, 1);
  const double expected = 0.992514883 * (1 - 10.0 / 50) * 0.970420396 * std::cos(30 * kDeg);
  EXPECT_NEAR(h->pair_contribution(a, b), expected, 2e-5);
  EXPECT_FLOAT_EQ(h->pair_contribution(a, b), h->pair_contribution(b, a));
  // Opposite azimuths: α = 40° (10° + 30°).
  const ObservationRay c = ray(30, 180, 10.0f, 2);
  // (Rays store their directions to 1/32767, observation.h: α is off by up to ~4e-5 rad here.)
  EXPECT_NEAR(h->pair_contribution(a, c), smith2018::contribution(40 * kDeg, 10.0f, std::cos(30 * kDeg), {}), 1e-4);
  // Beyond d_max nothing.
  EXPECT_EQ(h->pair_contribution(a, ray(30, 0, 51.0f, 3)), 0.0f);
}

TEST(Smith2018, SampleValuesSumPairsAndGainsSkipTheSameView) {
  const auto h = make();
  const ObservationRay rays[] = {ray(0, 0, 20, 0), ray(25, 0, 20, 1), ray(25, 90, 30, 2),  // sample 0
                                 ray(40, 45, 10, 5)};                                       // sample 1
  const std::uint32_t offset[] = {0, 3}, count[] = {3, 1};
  const ObservationListsView lists{rays, offset, count, 2};
  std::vector<float> values(2);
  h->sample_values(lists, {}, values);
  const float pairs = h->pair_contribution(rays[0], rays[1]) + h->pair_contribution(rays[0], rays[2]) +
                      h->pair_contribution(rays[1], rays[2]);
  EXPECT_GT(pairs, 0.1f);
  EXPECT_NEAR(values[0], pairs, 1e-6);
  EXPECT_EQ(values[1], 0.0f);  // one ray has no pair

  const ObservationRay added = ray(15, 30, 25, 7);
  const RayGainQuery queries[] = {{0, added}, {0, {added.dir_x(), added.dir_y(), added.distance_m, 1}}, {1, added}};
  std::vector<float> gains(3);
  h->ray_gains(lists, queries, gains);
  EXPECT_NEAR(gains[0], h->pair_contribution(added, rays[0]) + h->pair_contribution(added, rays[1]) +
                            h->pair_contribution(added, rays[2]), 1e-6);
  // With the id of view 1 the ray does not pair with view 1's own ray.
  EXPECT_NEAR(gains[1], h->pair_contribution(added, rays[0]) + h->pair_contribution(added, rays[2]), 1e-6);
  EXPECT_NEAR(gains[2], h->pair_contribution(added, rays[3]), 1e-6);
  // A subset of samples.
  const std::uint32_t subset[] = {0};
  std::vector<float> one(1);
  h->sample_values(lists, subset, one);
  EXPECT_EQ(one[0], values[0]);
}

TEST(Smith2018, ReachFromParametersOrGsd) {
  EXPECT_DOUBLE_EQ(make()->max_distance_m(), 50.0);
  EXPECT_DOUBLE_EQ(make({{"max_distance_m", 20.0}})->max_distance_m(), 20.0);
  const Camera camera;
  EXPECT_NEAR(make({{"max_distance_m", 0.0}, {"target_gsd_m", 0.01}})->max_distance_m(),
              camera.distance_for_gsd(0.01), 1e-9);
  EXPECT_THROW(make({{"max_distance_m", 0.0}}), ConfigError);
}

TEST(Smith2018, ConstantsAreParameters) {
  const auto h = make({{"k1", 10.0}, {"alpha1_deg", 5.0}, {"k3", 4.0}, {"alpha3_deg", 60.0}});
  const ObservationRay a = ray(0, 0, 0.0f, 0), b = ray(20, 0, 0.0f, 1);
  const double a20 = 20 * kDeg;
  const double w1 = 1 / (1 + std::exp(-10 * (a20 - 5 * kDeg))), w3 = 1 - 1 / (1 + std::exp(-4 * (a20 - 60 * kDeg)));
  EXPECT_NEAR(h->pair_contribution(a, b), w1 * w3 * std::cos(a20), 1e-5);
}

TEST(Smith2018, DeviceEntryPointsMatchTheBuild) {
  const auto h = make();
#if defined(RECONPLAN_WITH_CUDA)
  EXPECT_TRUE(h->specs().has_device_code);
#else
  EXPECT_FALSE(h->specs().has_device_code);
  EXPECT_THROW(h->device_sample_values({}, nullptr, 0, nullptr, nullptr), DeviceError);
#endif
}

}  // namespace
}  // namespace reconplan
