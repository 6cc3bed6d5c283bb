#pragma once
// An optional second ceiling, relative to the take-off point (issue 16): many authorities and
// operators limit the height above the take-off point as well as the height above the ground
// below the drone. Over a slope the two differ; the plan keeps to both.
//
// TakeoffCeilingAirspace wraps any airspace and adds the horizontal plane z = takeoff ground +
// ceiling as an extra boundary: a point is safe if it is safe in the wrapped airspace and below the
// plane. The clearance stays a lower bound on the distance to the unsafe region (the minimum of the
// wrapped one and the exact distance to the plane), so segment tests stay exact.
#include <memory>

#include "reconplan/airspace/airspace.h"

namespace reconplan {

class TakeoffCeilingAirspace final : public Airspace {
 public:
  /// `takeoff_ground_z`: the ground height at the take-off point; the plane lies `ceiling_m`
  /// above it. Throws InputError when the plane is below the whole safe region of `inner`.
  TakeoffCeilingAirspace(std::unique_ptr<Airspace> inner, double takeoff_ground_z, double ceiling_m);

  bool is_safe(const Vec3d& p) const override;
  double clearance(const Vec3d& p) const override;
  /// Below the plane at both ends is below it all along; the wrapped test for the rest.
  bool is_segment_safe(const Vec3d& a, const Vec3d& b) const override;
  Box3d bounds() const override;
  double ground_height(const Vec2d& xy) const override { return inner_->ground_height(xy); }
  std::string description() const override;
  nlohmann::json statistics() const override;

  double ceiling_z() const { return ceiling_z_; }

 private:
  std::unique_ptr<Airspace> inner_;
  double takeoff_ground_z_, ceiling_m_, ceiling_z_;
};

}  // namespace reconplan
