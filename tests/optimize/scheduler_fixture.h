#pragma once
// An optimization problem on the analytic backend over the tight city block (shared by the
// scheduler, nlopt and plugin tests).
#include <memory>
#include <vector>

#include "analytic_backend.h"
#include "reconplan/airspace/min_distance_airspace.h"
#include "reconplan/optimize/optimizer.h"
#include "tight_scene.h"

namespace reconplan::test {

constexpr double kTestDmax = 30.0;

struct AnalyticProblem {
  std::unique_ptr<AnalyticBackend> backend;
  std::unique_ptr<MinDistanceAirspace> airspace;
  OptimizationProblem problem;

  /// A 3 × 3 grid of nadir views (50 m apart) at `altitude` over a 150 × 150 m ground with the
  /// tight block of four buildings in its middle (boxes [55, 71]², streets x, y ∈ [71, 79]); with
  /// `in_streets` the middle row flies low along the street x = 75 (tight spaces).
  explicit AnalyticProblem(std::uint64_t seed = 1, double altitude = 20.0, bool in_streets = false) {
    backend = std::make_unique<AnalyticBackend>(AnalyticBackend::ground_grid(150.0, 3.0), kTestDmax);
    airspace = std::make_unique<MinDistanceAirspace>(tight_block(150.0f, 55.0f), MinDistanceAirspaceOptions{});
    problem.backend = backend.get();
    problem.airspace = airspace.get();
    problem.max_view_distance_m = kTestDmax;
    problem.scene_bounds = Box3d(Vec3d(0, 0, 0), Vec3d(150, 150, 20));
    problem.seed = seed;
    problem.samples = &backend->samples();
    for (double y : {25.0, 75.0, 125.0}) {
      for (double x : {25.0, 75.0, 125.0}) {
        ViewPose v;
        v.position = Vec3d(x, y, altitude);
        if (in_streets && y == 75.0) v.position = Vec3d(75.0, 45.0 + 0.4 * x, 8.0);  // in the street
        problem.initial_views.push_back(v);
      }
    }
  }
};

inline bool same_views(const std::vector<ViewPose>& a, const std::vector<ViewPose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].position != b[i].position || a[i].yaw_deg != b[i].yaw_deg || a[i].pitch_deg != b[i].pitch_deg) return false;
  }
  return true;
}

}  // namespace reconplan::test
