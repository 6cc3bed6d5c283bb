#pragma once
// The flyable (safe) airspace, as seen by the optimizer and the tour solvers. Implementations:
// MinDistanceAirspace (minimum distance to the proxy surface, floor, ceiling, bounds; issue 6) and
// HeightMapAirspace (the dilated height map of §4.1; issue 4).
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "reconplan/geometry/types.h"

namespace reconplan {

class Airspace {
 public:
  virtual ~Airspace() = default;

  /// True if a drone may be at p.
  virtual bool is_safe(const Vec3d& p) const = 0;
  /// A lower bound on the distance from p to the unsafe region: > 0 inside the safe region (how
  /// far p may move in any direction and stay safe), ≤ 0 outside. Used for boundary penalties and
  /// for conservative segment tests.
  virtual double clearance(const Vec3d& p) const = 0;
  /// True if every point of the segment is safe. The default sphere-traces with clearance()
  /// (exact for a conservative clearance); implementations may override with something faster.
  virtual bool is_segment_safe(const Vec3d& a, const Vec3d& b) const;
  /// A box containing the whole safe region (optimizer bounds).
  virtual Box3d bounds() const = 0;
  /// Height of the ground (lowest surface) below/around p, used for "metres above ground".
  virtual double ground_height(const Vec2d& xy) const = 0;
  virtual std::string description() const = 0;
  virtual nlohmann::json statistics() const { return nlohmann::json::object(); }
};

}  // namespace reconplan
