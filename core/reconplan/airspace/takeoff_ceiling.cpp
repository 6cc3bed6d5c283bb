#include "reconplan/airspace/takeoff_ceiling.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reconplan/util/error.h"

namespace reconplan {

TakeoffCeilingAirspace::TakeoffCeilingAirspace(std::unique_ptr<Airspace> inner, double takeoff_ground_z, double ceiling_m)
    : inner_(std::move(inner)), takeoff_ground_z_(takeoff_ground_z), ceiling_m_(ceiling_m),
      ceiling_z_(takeoff_ground_z + ceiling_m) {
  if (!inner_) throw Error("TakeoffCeilingAirspace: no airspace to wrap");
  if (!std::isfinite(takeoff_ground_z) || !(ceiling_m > 0.0) || !std::isfinite(ceiling_m))
    throw InputError(fmt::format("airspace.ceiling_above_takeoff_m: needs a finite take-off ground and a positive "
                                 "ceiling (got ground {:.2f} m, ceiling {:.2f} m)", takeoff_ground_z, ceiling_m));
  const Box3d inner_bounds = inner_->bounds();
  if (ceiling_z_ <= inner_bounds.min().z()) {
    throw InputError(fmt::format("airspace.ceiling_above_takeoff_m = {:.1f} m puts the ceiling at z = {:.2f} m, below "
                                 "the lowest point of the airspace ({:.2f} m; the take-off ground is at {:.2f} m): "
                                 "raise it, or take off higher up (flights.home)",
                                 ceiling_m, ceiling_z_, inner_bounds.min().z(), takeoff_ground_z));
  }
}

double TakeoffCeilingAirspace::clearance(const Vec3d& p) const {
  return std::min(inner_->clearance(p), ceiling_z_ - p.z());
}

bool TakeoffCeilingAirspace::is_safe(const Vec3d& p) const { return p.z() < ceiling_z_ && inner_->is_safe(p); }

bool TakeoffCeilingAirspace::is_segment_safe(const Vec3d& a, const Vec3d& b) const {
  return a.z() < ceiling_z_ && b.z() < ceiling_z_ && inner_->is_segment_safe(a, b);
}

Box3d TakeoffCeilingAirspace::bounds() const {
  Box3d box = inner_->bounds();
  box.max().z() = std::min(box.max().z(), ceiling_z_);
  return box;
}

std::string TakeoffCeilingAirspace::description() const {
  return fmt::format("{}; at most {:.1f} m above the take-off ground (z ≤ {:.2f} m)", inner_->description(),
                     ceiling_m_, ceiling_z_);
}

nlohmann::json TakeoffCeilingAirspace::statistics() const {
  nlohmann::json s = inner_->statistics();
  s["ceiling_above_takeoff_m"] = ceiling_m_;
  s["takeoff_ground_z"] = takeoff_ground_z_;
  s["takeoff_ceiling_z"] = ceiling_z_;
  return s;
}

}  // namespace reconplan
