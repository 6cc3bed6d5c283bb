#include "reconplan/geometry/triangle_bvh.h"

#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "reconplan/util/error.h"
#include "test_meshes.h"

namespace reconplan {
namespace {

struct Triangle {
  Vec3d a, b, c;
};

Triangle triangle_of(const TriangleMesh& mesh, std::size_t i) {
  const Vec3i& t = mesh.triangles[i];
  return {mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
          mesh.vertices[t[2]].cast<double>()};
}

// Reference implementations, deliberately different from the BVH's: the closest point is the
// plane projection when it falls inside, else the best of the three edges; the ray hit is the
// plane intersection followed by three same-side tests.
Vec3d reference_closest_on_segment(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return a + t * (b - a);
}

bool reference_inside(const Triangle& t, const Vec3d& n, const Vec3d& q) {
  return (t.b - t.a).cross(q - t.a).dot(n) >= 0 && (t.c - t.b).cross(q - t.b).dot(n) >= 0 &&
         (t.a - t.c).cross(q - t.c).dot(n) >= 0;
}

double reference_distance(const Vec3d& p, const Triangle& t) {
  const Vec3d n = (t.b - t.a).cross(t.c - t.a).normalized();
  const Vec3d projected = p - n.dot(p - t.a) * n;
  if (reference_inside(t, n, projected)) return (p - projected).norm();
  return std::min({(p - reference_closest_on_segment(p, t.a, t.b)).norm(),
                   (p - reference_closest_on_segment(p, t.b, t.c)).norm(),
                   (p - reference_closest_on_segment(p, t.c, t.a)).norm()});
}

std::optional<double> reference_hit(const Vec3d& o, const Vec3d& d, const Triangle& t) {
  const Vec3d n = (t.b - t.a).cross(t.c - t.a);
  const double denom = n.dot(d);
  if (denom == 0.0) return std::nullopt;
  const double hit_t = n.dot(t.a - o) / denom;
  if (hit_t < 0.0 || !reference_inside(t, n, o + hit_t * d)) return std::nullopt;
  return hit_t;
}

TEST(TriangleBvh, ClosestPointMatchesBruteForceOnRandomSoup) {
  const TriangleMesh soup = test::make_triangle_soup(1000, 10.0f, 1.0f, 1);
  const TriangleBvh bvh(soup);
  EXPECT_EQ(bvh.num_triangles(), 1000u);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> where(-2.0, 12.0);
  for (int query = 0; query < 200; ++query) {
    const Vec3d p(where(rng), where(rng), where(rng));
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < soup.num_triangles(); ++i) {
      best = std::min(best, reference_distance(p, triangle_of(soup, i)));
    }
    const auto closest = bvh.closest_point(p);
    ASSERT_NEAR(closest.distance, best, 1e-9) << "query " << query;
    EXPECT_NEAR((closest.point - p).norm(), closest.distance, 1e-9);
    // The reported triangle contains the reported point.
    EXPECT_NEAR(reference_distance(closest.point, triangle_of(soup, closest.triangle)), 0.0, 1e-6);
  }
}

TEST(TriangleBvh, ClosestPointOnCubeRegionsAndMaxDistance) {
  const TriangleBvh bvh(test::make_unit_cube());
  auto c = bvh.closest_point(Vec3d(0.3, 0.4, 3.0));  // above the top face
  EXPECT_NEAR(c.distance, 2.0, 1e-12);
  EXPECT_TRUE(c.point.isApprox(Vec3d(0.3, 0.4, 1.0)));
  c = bvh.closest_point(Vec3d(2.0, 2.0, 2.0));  // corner region
  EXPECT_NEAR(c.distance, std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(c.point.isApprox(Vec3d(1, 1, 1)));
  c = bvh.closest_point(Vec3d(2.0, 0.5, -1.0));  // edge region
  EXPECT_NEAR(c.distance, std::sqrt(2.0), 1e-12);
  c = bvh.closest_point(Vec3d(0.5, 0.5, 0.6));  // inside: nearest face is the top one
  EXPECT_NEAR(c.distance, 0.4, 1e-12);
  EXPECT_TRUE(c.point.isApprox(Vec3d(0.5, 0.5, 1.0)));

  const auto none = bvh.closest_point(Vec3d(0.5, 0.5, 5.0), 3.5);
  EXPECT_TRUE(std::isinf(none.distance));
  const auto within = bvh.closest_point(Vec3d(0.5, 0.5, 5.0), 4.0);  // exactly at the limit
  EXPECT_NEAR(within.distance, 4.0, 1e-12);
}

TEST(TriangleBvh, RayHitsMatchBruteForceOnRandomSoup) {
  const TriangleMesh soup = test::make_triangle_soup(1000, 10.0f, 1.0f, 3);
  const TriangleBvh bvh(soup);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> where(-1.0, 11.0), dir(-1.0, 1.0);
  int hits = 0;
  for (int query = 0; query < 300; ++query) {
    const Vec3d o(where(rng), where(rng), where(rng));
    const Vec3d d = Vec3d(dir(rng), dir(rng), dir(rng)).normalized();
    std::optional<double> best;
    std::size_t best_triangle = 0;
    for (std::size_t i = 0; i < soup.num_triangles(); ++i) {
      const auto t = reference_hit(o, d, triangle_of(soup, i));
      if (t && (!best || *t < *best)) {
        best = t;
        best_triangle = i;
      }
    }
    const auto hit = bvh.intersect(o, d);
    ASSERT_EQ(hit.has_value(), best.has_value()) << "query " << query;
    if (!hit) continue;
    ++hits;
    EXPECT_NEAR(hit->t, *best, 1e-9);
    EXPECT_EQ(hit->triangle, best_triangle);
    // Barycentrics reproduce the hit point.
    const Triangle t = triangle_of(soup, hit->triangle);
    const Vec3d from_uv = (1 - hit->u - hit->v) * t.a + hit->u * t.b + hit->v * t.c;
    EXPECT_LT((from_uv - (o + hit->t * d)).norm(), 1e-9);
    // A segment ending just before the hit misses, one just beyond hits.
    EXPECT_EQ(bvh.segment_intersects(o, o + 0.999 * hit->t * d), false);
    EXPECT_TRUE(bvh.segment_intersects(o, o + 1.001 * hit->t * d));
    EXPECT_FALSE(bvh.intersect(o, d, 0.0, 0.999 * hit->t).has_value());
  }
  EXPECT_GT(hits, 50);  // the test exercises hits, not only misses
}

TEST(TriangleBvh, RayThroughSharedEdgeAndVertexIsNotLost) {
  const TriangleMesh plane = test::make_plane(4.0f, 4);  // grid of unit quads, diagonals
  const TriangleBvh bvh(plane);
  // Straight down through a grid vertex (shared by 6 triangles) and through a diagonal edge.
  for (const Vec3d& o : {Vec3d(2, 2, 5), Vec3d(1.5, 1.5, 5), Vec3d(3, 1.25, 5), Vec3d(0, 0, 5)}) {
    const auto hit = bvh.intersect(o, Vec3d(0, 0, -1));
    ASSERT_TRUE(hit.has_value()) << o.transpose();
    EXPECT_NEAR(hit->t, 5.0, 1e-12);
  }
  EXPECT_FALSE(bvh.intersect(Vec3d(4.001, 2, 5), Vec3d(0, 0, -1)).has_value());
  // Slanted rays from random origins aimed exactly at interior vertices and edge midpoints.
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> where(-3.0, 7.0);
  int misses = 0;
  for (const Vec3f& v : plane.vertices) {
    for (const Vec3d& offset : {Vec3d(0, 0, 0), Vec3d(0.125, 0, 0), Vec3d(0.125, 0.125, 0)}) {
      const Vec3d target = v.cast<double>() + offset;
      if (target.x() <= 0 || target.y() <= 0 || target.x() >= 4 || target.y() >= 4) continue;
      const Vec3d origin(where(rng), where(rng), 4.0 + where(rng));  // 1 to 11 m above
      misses += !bvh.intersect(origin, target - origin).has_value();
    }
  }
  EXPECT_EQ(misses, 0);
  EXPECT_FALSE(bvh.intersect(Vec3d(2, 2, 5), Vec3d(0, 0, 1)).has_value());  // pointing away
}

TEST(TriangleBvh, SegmentTouchingAndCoplanarCases) {
  const TriangleBvh bvh(test::make_unit_cube());
  EXPECT_TRUE(bvh.segment_intersects(Vec3d(0.5, 0.5, 2), Vec3d(0.5, 0.5, 0.5)));
  EXPECT_FALSE(bvh.segment_intersects(Vec3d(0.5, 0.5, 2), Vec3d(0.5, 0.5, 1.2)));
  EXPECT_TRUE(bvh.segment_intersects(Vec3d(0.5, 0.5, 2), Vec3d(0.5, 0.5, 1.0)));  // end on face
  EXPECT_FALSE(bvh.segment_intersects(Vec3d(2, 2, 2), Vec3d(3, 3, 3)));
  // In the plane of the top face: across it touches, beside it does not.
  EXPECT_TRUE(bvh.segment_intersects(Vec3d(-1, 0.5, 1), Vec3d(2, 0.5, 1)));
  EXPECT_FALSE(bvh.segment_intersects(Vec3d(-1, 2, 1), Vec3d(2, 2, 1)));
  // A degenerate segment (a point) on the surface touches it.
  EXPECT_TRUE(bvh.segment_intersects(Vec3d(0.2, 0.3, 1), Vec3d(0.2, 0.3, 1)));
  EXPECT_FALSE(bvh.segment_intersects(Vec3d(0.2, 0.3, 1.5), Vec3d(0.2, 0.3, 1.5)));
}

TEST(TriangleBvh, EmptyMeshAndBadInput) {
  const TriangleBvh empty{TriangleMesh{}};
  EXPECT_TRUE(std::isinf(empty.closest_point(Vec3d::Zero()).distance));
  EXPECT_FALSE(empty.intersect(Vec3d::Zero(), Vec3d::UnitZ()).has_value());
  EXPECT_FALSE(empty.segment_intersects(Vec3d::Zero(), Vec3d::UnitZ()));
  TriangleMesh bad = test::make_unit_cube();
  bad.triangles[0][2] = 99;
  EXPECT_THROW(TriangleBvh{bad}, InputError);
}

TEST(TriangleBvh, ManyCoincidentTrianglesStayCorrect) {
  // Identical centroids cannot be split: one big leaf must still answer correctly.
  TriangleMesh stack;
  for (int i = 0; i < 100; ++i) {
    TriangleMesh one = test::make_plane(1.0f, 1, 0.0f);
    one.triangles.pop_back();
    append_mesh(stack, one);
  }
  const TriangleBvh bvh(stack);
  EXPECT_NEAR(bvh.closest_point(Vec3d(0.9, 0.1, 1.0)).distance, 1.0, 1e-12);
  EXPECT_TRUE(bvh.intersect(Vec3d(0.9, 0.1, 1.0), Vec3d(0, 0, -1)).has_value());
}

TEST(TriangleBvh, BuildAndQueryAreFast) {
  // 150 × 150 × 2 = 45k triangles: the build takes ~0.03 s of CPU and a query a few microseconds;
  // the limits are generous because the test machine may be heavily loaded.
  const TriangleMesh grid = test::make_plane(100.0f, 150);
  const auto start = std::chrono::steady_clock::now();
  const TriangleBvh bvh(grid);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(build_s, 1.0);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> where(1.0, 99.0);  // the slanted rays stay on the plane
  const auto query_start = std::chrono::steady_clock::now();
  double sum = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3d p(where(rng), where(rng), 3.0);
    sum += bvh.closest_point(p).distance;
    sum += bvh.intersect(p, Vec3d(0.1, 0.2, -1.0)).value().t;
  }
  const double per_query_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - query_start).count() / 4000;
  EXPECT_LT(per_query_us, 50.0);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace reconplan
