#include "reconplan/trajectory/home.h"

#include <cmath>

#include <fmt/format.h>

#include "reconplan/util/error.h"

namespace reconplan {

Vec3d auto_home(const Airspace& airspace) {
  const Box3d bounds = airspace.bounds();
  const Vec3d corner = bounds.min();
  const Vec3d extent = bounds.max() - bounds.min();
  const int max_ring = static_cast<int>(std::ceil(std::max(extent.x(), extent.y())));
  constexpr double kStep = 1.0;          // metres between candidates on the ground
  constexpr double kHeightStep = 0.25;   // search upward from the ground in these steps
  constexpr double kMaxAboveGround = 20.0;
  // Rings of candidates at increasing Chebyshev distance from the corner (1 m inside the bounds).
  for (int ring = 0; ring <= max_ring; ++ring) {
    for (int i = 0; i <= ring; ++i) {
      for (const auto& [dx, dy] : {std::pair{i, ring}, std::pair{ring, i}}) {
        const Vec2d xy(corner.x() + kStep * (1 + dx), corner.y() + kStep * (1 + dy));
        if (xy.x() >= bounds.max().x() || xy.y() >= bounds.max().y()) continue;
        const double ground = airspace.ground_height(xy);
        if (!std::isfinite(ground)) continue;
        for (double h = kHeightStep; h <= kMaxAboveGround; h += kHeightStep) {
          const Vec3d p(xy.x(), xy.y(), ground + h);
          if (airspace.is_safe(p)) return p;
        }
      }
    }
  }
  throw InputError("flights.home = auto: no safe point near the ground was found in the airspace (" +
                   airspace.description() + "); set flights.home to [x, y, z]");
}

Vec3d resolve_home(const FlightOptions& options, const Airspace* airspace) {
  if (!options.home) {
    if (airspace == nullptr) throw InputError("flights.home = auto needs an airspace; set flights.home to [x, y, z]");
    return auto_home(*airspace);
  }
  const Vec3d home = *options.home;
  if (airspace != nullptr && !airspace->is_safe(home)) {
    throw InputError(fmt::format("flights.home ({:.2f}, {:.2f}, {:.2f}) is outside the safe airspace (inside a "
                                 "building, below the floor or out of bounds); move it or use 'auto'",
                                 home.x(), home.y(), home.z()));
  }
  return home;
}

}  // namespace reconplan
