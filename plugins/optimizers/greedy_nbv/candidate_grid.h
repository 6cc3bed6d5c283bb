#pragma once
// The candidate positions of the greedy next-best-view baseline: cell centres of a regular 3D grid
// over the safe airspace (up to a height above the scene), kept where the airspace allows a drone.
#include <cstddef>
#include <vector>

#include "reconplan/airspace/airspace.h"
#include "reconplan/geometry/types.h"

namespace reconplan {

struct CandidateGridOptions {
  std::size_t max_candidates = 1500;     ///< the grid spacing is chosen for about this many cells
  double max_height_above_scene_m = 30;  ///< top of the grid above the scene's highest point
};

/// Cell centres of a cubic grid over `region` (clipped to the airspace bounds and to
/// scene top + max_height_above_scene_m), with a spacing giving about max_candidates cells, of
/// which the safe ones are returned in x-fastest order. `spacing_m` receives the spacing used.
std::vector<Vec3d> candidate_grid(const Box3d& scene_bounds, const Airspace* airspace,
                                  const CandidateGridOptions& options, double* spacing_m = nullptr);

}  // namespace reconplan
