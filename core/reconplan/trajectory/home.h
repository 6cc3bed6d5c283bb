#pragma once
// The take-off (home) position.
#include "reconplan/airspace/airspace.h"
#include "reconplan/trajectory/trajectory_options.h"

namespace reconplan {

/// `auto`: the first point on the ground (lowest safe height above ground_height) nearest to the
/// south-west corner of the airspace bounds, searched outward on a 1 m grid. Throws InputError if
/// the airspace has no safe point near the ground.
Vec3d auto_home(const Airspace& airspace);

/// The configured home (checked to be inside the airspace) or auto_home. Throws InputError when
/// the configured home is unsafe (e.g. inside a building).
Vec3d resolve_home(const FlightOptions& options, const Airspace* airspace);

}  // namespace reconplan
