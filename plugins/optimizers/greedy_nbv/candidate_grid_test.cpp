// The greedy baseline's candidate grid: about the requested count, all safe, within the heights.
#include <gtest/gtest.h>

#include "candidate_grid.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

/// Safe above 5 m outside a central tower, inside a box.
class TestAirspace final : public Airspace {
 public:
  bool is_safe(const Vec3d& p) const override {
    return bounds().contains(p) && p.z() >= 5.0 && !(std::abs(p.x()) < 10 && std::abs(p.y()) < 10 && p.z() < 40);
  }
  double clearance(const Vec3d&) const override { return 1.0; }
  Box3d bounds() const override { return Box3d(Vec3d(-50, -50, 0), Vec3d(50, 50, 200)); }
  double ground_height(const Vec2d&) const override { return 0.0; }
  std::string description() const override { return "test"; }
};

TEST(CandidateGrid, CoversTheSafeAirspaceBelowTheHeightLimit) {
  const TestAirspace airspace;
  const Box3d scene(Vec3d(-40, -40, 0), Vec3d(40, 40, 35));
  CandidateGridOptions options;
  options.max_candidates = 1000;
  options.max_height_above_scene_m = 25;
  double spacing = 0;
  const auto points = candidate_grid(scene, &airspace, options, &spacing);
  // The grid spans 100 × 100 × 60 m: spacing ≈ (600000 / 1000)^(1/3) ≈ 8.4 m.
  EXPECT_NEAR(spacing, 8.43, 0.01);
  EXPECT_GT(points.size(), 700u);
  EXPECT_LE(points.size(), 1100u);
  for (const Vec3d& p : points) {
    EXPECT_TRUE(airspace.is_safe(p));
    EXPECT_LE(p.z(), 60.0);
  }
}

TEST(CandidateGrid, RejectsAnEmptyRegion) {
  const TestAirspace airspace;
  CandidateGridOptions options;
  options.max_height_above_scene_m = 1;
  EXPECT_THROW(candidate_grid(Box3d(Vec3d(0, 0, -300), Vec3d(1, 1, -250)), &airspace, options), InputError);
  EXPECT_THROW(candidate_grid(Box3d(), &airspace, options), InputError);
}

}  // namespace
}  // namespace reconplan
