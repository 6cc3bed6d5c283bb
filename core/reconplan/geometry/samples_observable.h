#pragma once
// Only observable samples (issue 16): surfaces inside or under other geometry — the ground under a
// building, the walls two building parts share, the bottom of a building standing on the ground
// plane, a roof under a tree's canopy — can be seen by no camera. Sampling them would count them
// as unseen forever and distort every figure (h ≥ 3, unseen fraction) and the objective.
//
// A sample is observable if one of 17 rays from just in front of it (1 cm along its normal),
// spread over its hemisphere (along the normal, 8 at 45° and 8 at 80° from it), is free:
//   - it hits nothing and does not point down (a ray that leaves the scene downwards has gone
//     under the ground), or
//   - its first hit is a front face at least 2.5 m away (room for a drone in between).
// A ray whose first hit is a back face shows that the sample lies inside a closed solid (the
// ground under a building, a wall two building parts share): the sample is unobservable at once.
// The few directions between the rays that could be free (a deep, narrow slot) are views no drone
// keeping its distance could take anyway.
#include <cstddef>

#include "reconplan/geometry/mesh.h"
#include "reconplan/geometry/samples.h"

namespace reconplan {

struct UnobservableSamples {
  std::size_t removed = 0;     ///< samples left out
  double removed_area_m2 = 0;  ///< the surface they stood for
};

/// Removes the unobservable samples of `samples` (in place, order kept), against `occluders`.
UnobservableSamples remove_unobservable_samples(SampleSet& samples, const TriangleMesh& occluders);

}  // namespace reconplan
