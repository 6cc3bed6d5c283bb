#include "reconplan/scene/polygon_triangulation.h"

#include <set>

#include <gtest/gtest.h>

#include "reconplan/util/error.h"

namespace reconplan::scene {
namespace {

std::vector<Vec2d> all_points(const std::vector<Vec2d>& outer, const std::vector<std::vector<Vec2d>>& holes) {
  std::vector<Vec2d> points = outer;
  for (const auto& h : holes) points.insert(points.end(), h.begin(), h.end());
  return points;
}

/// Checks the triangulation: counter-clockwise, no degenerate triangle, total area as expected,
/// and every vertex used (collinear vertices too: neighbours rely on them).
void expect_valid(const std::vector<Vec2d>& outer, const std::vector<std::vector<Vec2d>>& holes, double area) {
  const auto triangles = triangulate_polygon(outer, holes);
  const auto points = all_points(outer, holes);
  double total = 0.0;
  std::set<int> used;
  for (const auto& t : triangles) {
    const double a = signed_area({points[static_cast<std::size_t>(t[0])], points[static_cast<std::size_t>(t[1])],
                                  points[static_cast<std::size_t>(t[2])]});
    EXPECT_GT(a, 1e-9);
    total += a;
    used.insert(t.begin(), t.end());
  }
  EXPECT_NEAR(total, area, 1e-9 * std::max(1.0, area));
  EXPECT_EQ(used.size(), points.size());
}

TEST(PolygonTriangulation, SquareInEitherOrientation) {
  const std::vector<Vec2d> ccw{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  expect_valid(ccw, {}, 4.0);
  expect_valid({ccw.rbegin(), ccw.rend()}, {}, 4.0);
  EXPECT_EQ(triangulate_polygon(ccw).size(), 2u);
}

TEST(PolygonTriangulation, KeepsCollinearVertices) {
  // A slab side: the top edge carries the grid lines of the lots.
  expect_valid({{0, 0}, {3, 0}, {7, 0}, {12, 0}, {12, -1}, {0, -1}}, {}, 12.0);
  expect_valid({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}, {}, 4.0);
}

TEST(PolygonTriangulation, ConcaveShapes) {
  expect_valid({{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}}, {}, 64.0);                     // L
  expect_valid({{0, 0}, {9, 0}, {9, 9}, {6, 9}, {6, 3}, {3, 3}, {3, 9}, {0, 9}}, {}, 81.0 - 18.0);  // U
}

TEST(PolygonTriangulation, HolesIncludingAlignedPosts) {
  const std::vector<Vec2d> lot{{0, 0}, {30, 0}, {30, 20}, {0, 20}};
  const std::vector<Vec2d> footprint{{5, 5}, {15, 5}, {15, 15}, {5, 15}};
  expect_valid(lot, {footprint}, 600.0 - 100.0);
  // Posts on one line with the footprint's corners: bridges must not run along each other.
  std::vector<std::vector<Vec2d>> holes{footprint};
  for (double x : {18.0, 21.0, 24.0}) holes.push_back({{x, 5}, {x + 0.3, 5}, {x + 0.3, 5.3}, {x, 5.3}});
  for (double x : {18.0, 21.0, 24.0}) holes.push_back({{x, 14.7}, {x + 0.3, 14.7}, {x + 0.3, 15}, {x, 15}});
  expect_valid(lot, holes, 600.0 - 100.0 - 6 * 0.09);
  // A courtyard ring's outer wall seen from the roof: a hole in an L-shaped roof.
  expect_valid({{0, 0}, {20, 0}, {20, 8}, {8, 8}, {8, 20}, {0, 20}}, {{{2, 2}, {4, 2}, {4, 4}, {2, 4}}}, 256.0 - 4.0);
}

TEST(PolygonTriangulation, RejectsHoleOutside) {
  const std::vector<Vec2d> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_THROW(triangulate_polygon(square, {{{2, 2}, {3, 2}, {3, 3}, {2, 3}}}), Error);
  EXPECT_THROW(triangulate_polygon({{0, 0}, {1, 0}}), Error);
}

}  // namespace
}  // namespace reconplan::scene
