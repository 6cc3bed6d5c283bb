#include "reconplan/geometry/samples.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "reconplan/util/error.h"
#include "test_meshes.h"

namespace reconplan {
namespace {

bool same_samples(const SampleSet& a, const SampleSet& b) {
  return a.positions == b.positions && a.normals == b.normals && a.areas == b.areas &&
         a.triangles == b.triangles;
}

// Barycentric test: p lies in the triangle (within float tolerance) of mesh triangle t.
bool inside_triangle(const TriangleMesh& mesh, std::uint32_t t, const Vec3f& p) {
  const Vec3i& tri = mesh.triangles[t];
  const Vec3d a = mesh.vertices[tri[0]].cast<double>(), b = mesh.vertices[tri[1]].cast<double>(),
              c = mesh.vertices[tri[2]].cast<double>();
  const Vec3d n = (b - a).cross(c - a);
  const Vec3d q = p.cast<double>();
  const double scale = n.norm();
  const double w0 = (c - b).cross(q - b).dot(n) / (scale * scale);
  const double w1 = (a - c).cross(q - c).dot(n) / (scale * scale);
  const double w2 = 1.0 - w0 - w1;
  const double plane = std::abs(n.dot(q - a)) / scale;
  return w0 > -1e-5 && w1 > -1e-5 && w2 > -1e-5 && plane < 1e-4;
}

TEST(Samples, LargeTrianglesGetExactCountsAndAreas) {
  // 10 × 10 m as two triangles of 50 m²: at 25 / m² exactly 1250 samples each, 0.04 m² each.
  const TriangleMesh plane = test::make_plane(10.0f, 1);
  const SampleSet samples = sample_surface(plane, 25.0, 7);
  ASSERT_EQ(samples.size(), 2500u);
  double area = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    area += samples.areas[i];
    EXPECT_NEAR(samples.areas[i], 0.04f, 1e-6f);
    EXPECT_EQ(samples.normals[i], Vec3f(0, 0, 1));
    EXPECT_TRUE(inside_triangle(plane, samples.triangles[i], samples.positions[i]));
  }
  EXPECT_NEAR(area, 100.0, 1e-3);
}

TEST(Samples, CountOnSmallTrianglesIsWithinFewSigmaOfAreaTimesDensity) {
  // 24 × 24 × 2 triangles of 0.0868 m² on a 10 m plane: at 4 / m² each expects 0.347 samples.
  const TriangleMesh plane = test::make_plane(10.0f, 24);
  const double density = 4.0;
  const double expected = surface_area(plane) * density;
  const double p = expected / static_cast<double>(plane.num_triangles());
  const double sigma = std::sqrt(plane.num_triangles() * p * (1.0 - p));
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const SampleSet samples = sample_surface(plane, density, seed);
    EXPECT_NEAR(static_cast<double>(samples.size()), expected, 4.0 * sigma) << "seed " << seed;
    double area = 0.0;
    for (float a : samples.areas) area += a;
    // Each sample of a triangle with area·density < 1 stands for 1/density m².
    EXPECT_NEAR(area, samples.size() / density, 1e-6 * samples.size());
  }
}

TEST(Samples, CoversACubeWithOutwardNormals) {
  const TriangleMesh cube = test::make_box(Vec3f(0, 0, 0), Vec3f(2, 2, 2));
  const SampleSet samples = sample_surface(cube, 25.0, 3);
  EXPECT_EQ(samples.size(), 600u);  // 24 m², every triangle 2 m² → exactly 50 each
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Vec3f outward = samples.positions[i] - Vec3f(1, 1, 1);
    EXPECT_GT(samples.normals[i].dot(outward), 0.0f);
    EXPECT_TRUE(inside_triangle(cube, samples.triangles[i], samples.positions[i]));
  }
}

// χ² of sample counts over a cells × cells grid on the [0, size]² plane.
double chi_square(const SampleSet& samples, float size, int cells) {
  std::vector<int> counts(cells * cells, 0);
  for (const Vec3f& p : samples.positions) {
    const int i = std::min(cells - 1, static_cast<int>(p.x() / size * cells));
    const int j = std::min(cells - 1, static_cast<int>(p.y() / size * cells));
    ++counts[j * cells + i];
  }
  const double expected = static_cast<double>(samples.size()) / counts.size();
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}

TEST(Samples, UniformOverThePlane) {
  // Cells of the test grid (1 m) cut across the triangles, so any bias of the stratification
  // towards vertices, edges or the diagonal would show. 99 degrees of freedom: χ² > 150 has
  // p < 0.001 even for independent uniform samples; stratified ones are far more even.
  const TriangleMesh coarse = test::make_plane(10.0f, 1);
  const double chi2_coarse = chi_square(sample_surface(coarse, 25.0, 11), 10.0f, 10);
  EXPECT_LT(chi2_coarse, 150.0);
  const TriangleMesh fine = test::make_plane(10.0f, 7);  // 98 triangles, 25.5 samples each
  EXPECT_LT(chi_square(sample_surface(fine, 25.0, 12), 10.0f, 10), 150.0);

  // Halves: stratified sampling keeps the split very close to 50:50.
  const SampleSet samples = sample_surface(coarse, 25.0, 13);
  int west = 0;
  for (const Vec3f& p : samples.positions) west += p.x() < 5.0f;
  EXPECT_NEAR(west, 1250, 40);
  int south = 0;
  for (const Vec3f& p : samples.positions) south += p.y() < 5.0f;
  EXPECT_NEAR(south, 1250, 40);
}

TEST(Samples, StratifiedMoreEvenThanIndependentSampling) {
  // Stratification bounds the count in any small cell; independent sampling gives χ² ≈ dof.
  const TriangleMesh plane = test::make_plane(10.0f, 1);
  const double chi2 = chi_square(sample_surface(plane, 25.0, 21), 10.0f, 10);
  EXPECT_LT(chi2, 60.0);
}

TEST(Samples, DeterministicBySeedAndIndependentOfThreads) {
  const TriangleMesh soup = test::make_triangle_soup(3000, 20.0f, 1.0f, 5);
  const SampleSet a = sample_surface(soup, 25.0, 42);
  const SampleSet b = sample_surface(soup, 25.0, 42);
  EXPECT_TRUE(same_samples(a, b));
  const SampleSet c = sample_surface(soup, 25.0, 43);
  EXPECT_FALSE(same_samples(a, c));
  SampleSet single;
  tbb::task_arena one_thread(1);
  one_thread.execute([&] { single = sample_surface(soup, 25.0, 42); });
  EXPECT_TRUE(same_samples(a, single));
}

TEST(Samples, SkipsDegenerateTrianglesAndRejectsBadInput) {
  TriangleMesh mesh = test::make_plane(2.0f, 1);
  mesh.vertices.push_back(Vec3f(5, 5, 0));
  mesh.triangles.push_back(Vec3i(4, 4, 0));  // degenerate: no samples, no failure
  const SampleSet samples = sample_surface(mesh, 25.0, 1);
  EXPECT_EQ(samples.size(), 100u);
  for (std::uint32_t t : samples.triangles) EXPECT_LT(t, 2u);

  EXPECT_THROW(sample_surface(mesh, 0.0, 1), ConfigError);
  EXPECT_THROW(sample_surface(mesh, -3.0, 1), ConfigError);
  EXPECT_THROW(sample_surface(mesh, std::nan(""), 1), ConfigError);
  mesh.triangles.push_back(Vec3i(0, 1, 9));
  EXPECT_THROW(sample_surface(mesh, 25.0, 1), InputError);
  EXPECT_TRUE(sample_surface(TriangleMesh{}, 25.0, 1).empty());
}

}  // namespace
}  // namespace reconplan
