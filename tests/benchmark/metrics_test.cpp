// Accuracy and completeness on synthetic cases with known answers.
#include <gtest/gtest.h>

#include "reconplan/benchmark/reconstruction_metrics.h"
#include "reconplan/geometry/samples.h"
#include "test_meshes.h"

namespace reconplan {
namespace {

std::vector<Vec3d> as_points(const SampleSet& s) {
  std::vector<Vec3d> out;
  for (const Vec3f& p : s.positions) out.push_back(p.cast<double>());
  return out;
}

TEST(ReconstructionMetrics, TheGroundTruthItselfIsPerfect) {
  const TriangleMesh box = test::box_mesh({0, 0, 0}, {1, 1, 1});
  MetricsOptions options;
  options.seed = 9;
  // The same samples the completeness uses (same seed, as many as the reconstruction has points).
  const SampleSet points = sample_surface(box, 3000.0, options.seed);
  const auto m = evaluate_reconstruction(as_points(points), box, TriangleBvh(box), options);
  ASSERT_EQ(m.accuracy_m.size(), 2u);
  EXPECT_LT(m.accuracy_m[0], 1e-5);
  EXPECT_LT(m.accuracy_m[1], 1e-5);
  for (double c : m.completeness) EXPECT_DOUBLE_EQ(c, 1.0);
  EXPECT_EQ(m.ground_truth_samples, m.points);
}

TEST(ReconstructionMetrics, ACopyOffsetByAKnownDistance) {
  const TriangleMesh box = test::box_mesh({0, 0, 0}, {1, 1, 1});
  const SampleSet samples = sample_surface(box, 4000.0, 2);
  // Outward along the face normal: on a convex box every point is exactly 3 cm from the surface.
  std::vector<Vec3d> points;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    points.push_back((samples.positions[i] + 0.03f * samples.normals[i]).cast<double>());
  }
  MetricsOptions options;
  const auto m = evaluate_reconstruction(points, box, TriangleBvh(box), options);
  EXPECT_NEAR(m.accuracy_m[0], 0.03, 1e-4);
  EXPECT_NEAR(m.accuracy_m[1], 0.03, 1e-4);
  EXPECT_NEAR(m.mean_distance_m, 0.03, 1e-4);
  ASSERT_EQ(m.completeness.size(), 3u);
  EXPECT_GT(m.completeness[0], 0.999);  // 7.5 cm
  EXPECT_GT(m.completeness[1], 0.99);   // 5 cm: needs a point within 4 cm in the plane
  EXPECT_EQ(m.completeness[2], 0.0);    // 2 cm: nothing is that close
}

TEST(ReconstructionMetrics, ACopyWithOneBuildingMissing) {
  TriangleMesh scene = test::ground_quad(5.0f);          // 100 m²
  const TriangleMesh kept = test::box_mesh({-4, -4, 0}, {-2, -2, 2}, false);   // 20 m²
  const TriangleMesh missing = test::box_mesh({1, 1, 0}, {3, 3, 2}, false);    // 20 m²
  append_mesh(scene, kept);
  append_mesh(scene, missing);
  TriangleMesh reconstructed = test::ground_quad(5.0f);
  append_mesh(reconstructed, kept);
  const std::vector<Vec3d> points = as_points(sample_surface(reconstructed, 600.0, 4));
  const auto m = evaluate_reconstruction(points, scene, TriangleBvh(scene), MetricsOptions{});
  EXPECT_LT(m.accuracy_m[1], 1e-5);  // every point lies on the ground truth
  // Missing: 20 of 140 m² (less a thin strip at the missing box's foot, within reach of the ground).
  const double expected = 120.0 / 140.0;
  EXPECT_NEAR(m.completeness[0], expected, 0.012);
  EXPECT_GT(m.completeness[0], 0.84);
}

TEST(ReconstructionMetrics, QuantilesAndTables) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(quantile(v, 0.90), 90.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.95), 95.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 100.0);
  MetricsRow row{"simplex", 120, {}};
  row.metrics.accuracy_m = {0.019, 0.028};
  row.metrics.completeness = {0.5809, 0.5405, 0.4570};
  const MetricsOptions options;
  const std::string md = metrics_table_markdown("GOTH-1", {&row, 1}, options);
  EXPECT_NE(md.find("| simplex (120) | 0.019 | 0.028 | 58.09 | 54.05 | 45.70 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Error [m] 90 %"), std::string::npos) << md;
  const std::string csv = metrics_table_csv({&row, 1}, options);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "method,views,error_90_m,error_95_m,completeness_0.075m_pct,completeness_0.050m_pct,"
            "completeness_0.020m_pct,points,mean_error_m");
}

}  // namespace
}  // namespace reconplan
