// Evaluating a view set end to end (config → plugins → session → figures → files) on a scene
// with known answers: one plane seen by two nadir views, h computed by hand from Eq. 2-6.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "reconplan/config/config_node.h"
#include "reconplan/io/mesh_io.h"
#include "reconplan/planning/engine_session.h"
#include "reconplan/planning/evaluation_report.h"
#include "reconplan/planning/svg_histogram.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

TriangleMesh plane(double hx, double hy) {
  TriangleMesh m;
  m.vertices = {Vec3f(-hx, -hy, 0), Vec3f(hx, -hy, 0), Vec3f(hx, hy, 0), Vec3f(-hx, hy, 0)};
  m.triangles = {Vec3i(0, 1, 2), Vec3i(0, 2, 3)};
  return m;
}

// c(s, V1, V2) of Smith et al. 2018 with the paper's constants, in double.
double expected_pair(const Vec3d& s, const Vec3d& c1, const Vec3d& c2, double d_max) {
  const Vec3d a = (c1 - s).normalized(), b = (c2 - s).normalized();
  const double alpha = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  const double cos_theta = std::min(a.z(), b.z());  // normal +z
  const double d = std::max((c1 - s).norm(), (c2 - s).norm());
  const double w1 = 1 / (1 + std::exp(-32 * (alpha - M_PI / 16)));
  const double w2 = 1 - std::min(d / d_max, 1.0);
  const double w3 = 1 - 1 / (1 + std::exp(-8 * (alpha - M_PI / 4)));
  return w1 * w2 * w3 * cos_theta;
}

class Evaluation : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_ = PluginRegistry::discover();
    if (!registry_.find(PluginKind::Backend, "cpu") || !registry_.find(PluginKind::Heuristic, "smith2018")) {
      GTEST_SKIP() << "the cpu backend and smith2018 plugins are not built next to reconplan_core";
    }
  }
  PluginRegistry registry_;
};

TEST_F(Evaluation, TwoNadirViewsOfOnePlane) {
  const ConfigNode root = default_config({"sampling.density_per_m2=4", "heuristic.max_distance_m=40", "seed=3"});
  const Camera camera;
  auto session = make_engine_session(plane(5, 4), camera, root, registry_);
  ASSERT_GT(session->samples.size(), 100u);
  // Both views see the whole plane: at 20 m the reduced footprint is about 15.3 × 10.0 m.
  ViewPose v1, v2;
  v1.position = Vec3d(-2, 0, 20);
  v2.position = Vec3d(2, 0, 20);
  session->backend->set_views(std::vector<ViewPose>{v1, v2});
  const EngineFigures f = session->backend->figures();
  const std::vector<float> h = session->backend->sample_values();
  double objective = 0;
  for (std::size_t s = 0; s < h.size(); ++s) {
    const double e = expected_pair(session->samples.positions[s].cast<double>(), v1.position, v2.position, 40.0);
    // Rays store directions to 1/32767 (observation.h); near α1 the slope of w1 is 8/rad, so the
    // stored α's error of up to ~4e-5 rad moves h by up to ~3e-4.
    ASSERT_NEAR(h[s], e, 3e-4) << "sample " << s;
    objective += (3 - e) * (3 - e);
  }
  // The centre of the plane: α = 2·atan(2/20), d = √404, θ = atan(2/20).
  const double centre = expected_pair(Vec3d::Zero(), v1.position, v2.position, 40.0);
  EXPECT_NEAR(centre, 0.256978, 2e-5);  // by hand: α = 11.42°
  EXPECT_EQ(f.num_unseen, 0u);
  EXPECT_EQ(f.num_active_views, 2u);
  EXPECT_EQ(f.fraction_h_ge_hmax, 0.0);
  // O sums (3 − h)² of the stored (quantized) rays: relative agreement to 1e-5.
  EXPECT_NEAR(f.objective, objective, 1e-5 * objective);
  EXPECT_NEAR(session->backend->objective(), objective, 1e-5 * objective);
  EXPECT_EQ(f.num_observation_rays, 2 * h.size());

  // Outputs: the PLY carries h and colours, the histogram is an SVG with all samples.
  const auto dir = std::filesystem::temp_directory_path() / "reconplan_evaluation_test";
  std::filesystem::remove_all(dir);
  const auto files = write_evaluation_outputs(dir, "", session->samples, h, 3.0f);
  const PointCloud cloud = read_point_cloud_ply(files["samples_ply"].get<std::string>());
  ASSERT_EQ(cloud.values.size(), h.size());
  EXPECT_NEAR(cloud.values[0], h[0], 1e-6);
  ASSERT_EQ(cloud.colors.size(), h.size());
  const auto c = reconstructability_color(h[0]);
  EXPECT_EQ(cloud.colors[0].x(), c[0]);
  std::ifstream svg(files["h_histogram_svg"].get<std::string>());
  const std::string text((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find(std::to_string(h.size()) + " samples"), std::string::npos);
}

TEST_F(Evaluation, UnseenSamplesCostLambdaPlusDeficit) {
  const ConfigNode root = default_config({"sampling.density_per_m2=2", "engine.lambda=2.5"});
  auto session = make_engine_session(plane(5, 4), Camera{}, root, registry_);
  ViewPose away;
  away.position = Vec3d(200, 0, 20);  // beyond d_max: sees nothing
  session->backend->set_views(std::vector<ViewPose>{away});
  const EngineFigures f = session->backend->figures();
  EXPECT_EQ(f.num_unseen, session->samples.size());
  EXPECT_NEAR(f.objective, session->samples.size() * (2.5 + 9.0), 1e-6);
  // One view: every sample seen once, h = 0, no λ.
  ViewPose above;
  above.position = Vec3d(0, 0, 20);
  session->backend->set_views(std::vector<ViewPose>{above});
  EXPECT_NEAR(session->backend->figures().objective, session->samples.size() * 9.0, 1e-6);
}

TEST(EvaluationReport, ColourMapAndHistogram) {
  EXPECT_EQ(reconstructability_color(0.0f), (std::array<std::uint8_t, 3>{68, 1, 84}));
  EXPECT_EQ(reconstructability_color(3.0f), (std::array<std::uint8_t, 3>{253, 231, 37}));
  EXPECT_EQ(reconstructability_color(7.0f), reconstructability_color(3.0f));  // clamped
  EXPECT_EQ(reconstructability_color(-1.0f), reconstructability_color(0.0f));
  const std::vector<float> values = {0.1f, 0.2f, 2.9f, 10.0f};
  HistogramPlot plot;
  plot.lo = 0, plot.hi = 3, plot.bins = 3;
  const std::string svg = histogram_svg(values, plot);
  EXPECT_NE(svg.find("<title>2</title>"), std::string::npos);  // bins [0,1): 2, [2,3]+overflow: 2
  plot.hi = 0;
  EXPECT_THROW(histogram_svg(values, plot), Error);
}

}  // namespace
}  // namespace reconplan
