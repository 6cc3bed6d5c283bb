// Helmert (Umeyama) alignment and ICP with scale (paper §5.3).
#include <random>

#include <gtest/gtest.h>

#include "reconplan/benchmark/similarity_alignment.h"
#include "reconplan/geometry/samples.h"
#include "reconplan/util/error.h"
#include "test_meshes.h"

namespace reconplan {
namespace {

Similarity known_similarity() {
  Similarity s;
  s.scale = 1.7;
  s.rotation = Eigen::AngleAxisd(0.6, Vec3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  s.translation = Vec3d(12.0, -4.0, 30.0);
  return s;
}

double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(Helmert, RecoversAKnownSimilarityFromNoisyCorrespondences) {
  const Similarity truth = known_similarity();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> spread(-40.0, 40.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Vec3d> source, target;
  for (int i = 0; i < 30; ++i) {
    const Vec3d p(spread(rng), spread(rng), 0.3 * spread(rng));
    source.push_back(p);
    target.push_back(truth.apply(p) + Vec3d(noise(rng), noise(rng), noise(rng)));
  }
  const Similarity found = umeyama_similarity(source, target);
  EXPECT_NEAR(found.scale, truth.scale, 1e-3);
  EXPECT_LT(rotation_angle_between(found.rotation, truth.rotation), 1e-3);
  EXPECT_LT((found.translation - truth.translation).norm(), 0.05);
  // The residual is the noise (σ = 1 cm per axis → RMS ≈ 1.7 cm), not a misfit.
  EXPECT_LT(alignment_rms(found, source, target), 0.03);
  EXPECT_NEAR(found.rotation.determinant(), 1.0, 1e-9);
}

TEST(Helmert, ExactForFourNoiseFreeCameras) {
  const Similarity truth = known_similarity();
  const std::vector<Vec3d> source = {{0, 0, 0}, {10, 0, 1}, {0, 8, 2}, {5, 5, 9}};
  std::vector<Vec3d> target;
  for (const Vec3d& p : source) target.push_back(truth.apply(p));
  const Similarity found = umeyama_similarity(source, target);
  EXPECT_NEAR(found.scale, truth.scale, 1e-9);
  EXPECT_LT(alignment_rms(found, source, target), 1e-9);
}

TEST(Helmert, RejectsTooFewOrCollinearPositions) {
  const std::vector<Vec3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(umeyama_similarity(two, two), InputError);
  const std::vector<Vec3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_THROW(umeyama_similarity(line, line), InputError);
  const std::vector<Vec3d> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(umeyama_similarity(three, line), InputError);
}

TEST(Icp, WithScaleConvergesFromAPerturbedStart) {
  // An L of boxes on a ground plane: no sliding direction, so ICP is well posed.
  TriangleMesh mesh = test::ground_quad(6.0f);
  append_mesh(mesh, test::box_mesh({-4, -4, 0}, {-1, 3, 3}, false));
  append_mesh(mesh, test::box_mesh({1, -3, 0}, {4, -1, 5}, false));
  const TriangleBvh bvh(mesh);
  const SampleSet samples = sample_surface(mesh, 15.0, 5);

  // The "reconstruction" lives in a frame that differs from the scene by a similarity.
  Similarity scene_from_rec;
  scene_from_rec.scale = 1.05;
  scene_from_rec.rotation = Eigen::AngleAxisd(0.04, Vec3d(0.2, 0.1, 1.0).normalized()).toRotationMatrix();
  scene_from_rec.translation = Vec3d(0.25, -0.15, 0.1);
  const Eigen::Matrix3d rec_rotation = scene_from_rec.rotation.transpose();
  std::vector<Vec3d> points;
  for (const Vec3f& p : samples.positions) {
    points.push_back(rec_rotation * (p.cast<double>() - scene_from_rec.translation) / scene_from_rec.scale);
  }
  const IcpResult result = icp_with_scale(points, bvh, Similarity{}, {200, 1e-6, 1.0, 50000, true});
  EXPECT_TRUE(result.converged);
  EXPECT_LT(result.rms, 1e-3);
  EXPECT_NEAR(result.transform.scale, scene_from_rec.scale, 1e-3);
  EXPECT_LT(rotation_angle_between(result.transform.rotation, scene_from_rec.rotation), 1e-3);
  EXPECT_LT((result.transform.translation - scene_from_rec.translation).norm(), 5e-3);
}

TEST(Icp, FailsClearlyWhenNothingIsNearTheSurface) {
  const TriangleBvh bvh(test::ground_quad(1.0f));
  const std::vector<Vec3d> far = {{0, 0, 50}, {0.5, 0, 50}, {0, 0.5, 50}};
  EXPECT_THROW(icp_with_scale(far, bvh, Similarity{}), InputError);
}

}  // namespace
}  // namespace reconplan
