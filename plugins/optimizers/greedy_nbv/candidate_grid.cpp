#include "candidate_grid.h"

#include <algorithm>
#include <cmath>

#include "reconplan/util/error.h"

namespace reconplan {

std::vector<Vec3d> candidate_grid(const Box3d& scene_bounds, const Airspace* airspace,
                                  const CandidateGridOptions& options, double* spacing_m) {
  if (scene_bounds.isEmpty()) throw InputError("greedy_nbv: the scene bounds are empty (no proxy geometry?)");
  if (options.max_candidates == 0) throw ConfigError("greedy_nbv: max_candidates must be positive");
  // Without an airspace the grid spans the space above the scene's highest point.
  Box3d region = scene_bounds;
  region.min().z() = scene_bounds.max().z() + 1.0;
  if (airspace) region = airspace->bounds();
  region.max().z() = std::min(region.max().z(), scene_bounds.max().z() + options.max_height_above_scene_m);
  if (region.isEmpty() || region.max().z() <= region.min().z()) {
    throw InputError("greedy_nbv: the airspace has no room below scene top + max_height_above_scene_m (" +
                     std::to_string(options.max_height_above_scene_m) + " m); raise max_height_above_scene_m");
  }
  const Vec3d size = region.sizes();
  const double spacing = std::cbrt(size.prod() / static_cast<double>(options.max_candidates));
  if (spacing_m) *spacing_m = spacing;
  const auto cells = [&](double extent) { return std::max<long>(1, std::lround(extent / spacing)); };
  const long nx = cells(size.x()), ny = cells(size.y()), nz = cells(size.z());
  std::vector<Vec3d> points;
  points.reserve(static_cast<std::size_t>(nx * ny * nz));
  for (long k = 0; k < nz; ++k) {
    for (long j = 0; j < ny; ++j) {
      for (long i = 0; i < nx; ++i) {
        const Vec3d p = region.min() + Vec3d((i + 0.5) * size.x() / nx, (j + 0.5) * size.y() / ny,
                                             (k + 0.5) * size.z() / nz);
        if (!airspace || airspace->is_safe(p)) points.push_back(p);
      }
    }
  }
  return points;
}

}  // namespace reconplan
