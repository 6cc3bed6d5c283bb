#pragma once
// Why no route reaches a point, in terms a user can act on (issue 16): the safe height interval
// above it. On steep terrain the usual cause is an airspace squeezed into a sliver between the
// obstacles and the ceiling.
#include <string>

#include "reconplan/airspace/airspace.h"

namespace reconplan {

/// The safe height interval of the column above p's (x, y) that contains p (or the nearest one),
/// its thickness and the ground there, with the keys to change when it is a sliver or empty.
/// One line, for error messages; scans the column at 0.25 m.
std::string describe_vertical_room(const Airspace& airspace, const Vec3d& p);

}  // namespace reconplan
