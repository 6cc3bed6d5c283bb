#pragma once
// The orientation search of §4.2, backend-independent: given, for one candidate camera position,
// the unit directions towards the samples that it could see and each sample's gain
// g(s) = cost(h, n) − cost(h + Δh, n + 1), find the orientation within the gimbal's pitch range
// whose frustum collects the largest total gain.
//   1. Bin every gain by direction on an icosphere (spherical histogram).
//   2. Convolve: for every icosphere direction inside the pitch range, the sum of the bins whose
//      centres fall inside the frustum centred on that direction (kernels precomputed once).
//   3. Refine the best few, mutually separated directions on the yaw × pitch grid at the
//      orientation resolution (coarse pass, then the full resolution around the best), testing
//      every sample against the real rectangular frustum with margin.
//   4. The winner's gain is recomputed exactly (double sum) over all samples.
// Deterministic: ties go to the first orientation in a fixed order.
#include <cstdint>
#include <span>
#include <vector>

#include "reconplan/engine/frustum.h"
#include "reconplan/engine/icosphere.h"
#include "reconplan/engine/orientation_grid.h"
#include "reconplan/engine/orientation_rules.h"

namespace reconplan {

struct OrientationSearchSettings {
  FrustumShape frustum;            ///< the planning frustum (FOV reduced by the margin)
  double min_pitch_deg = -90.0;
  double max_pitch_deg = 0.0;
  double resolution_deg = 2.5;
  int subdivisions = 3;
  int num_peaks = 3;               ///< histogram maxima refined
  int refine_steps = 2;            ///< half-width of the refinement window in grid steps (pitch)
};

struct OrientationChoice {
  double yaw_deg = 0.0;
  double pitch_deg = -90.0;
  double gain = 0.0;               ///< Σ g(s) over samples in the frustum
  std::uint32_t count = 0;         ///< number of those samples
};

/// Directions in structure-of-arrays form (unit vectors camera → sample, world frame).
struct GainDirections {
  std::span<const float> x, y, z, gain;
  std::size_t size() const { return gain.size(); }
};

class OrientationSearch {
 public:
  explicit OrientationSearch(const OrientationSearchSettings& settings);

  /// The best orientation (see the file comment). With no samples: nadir-most grid orientation, gain 0.
  OrientationChoice search(const GainDirections& samples) const;
  /// Exact total gain and count of the samples inside the frustum of (yaw, pitch).
  OrientationChoice evaluate(double yaw_deg, double pitch_deg, const GainDirections& samples) const;

  const OrientationGrid& grid() const { return grid_; }
  const Icosphere& icosphere() const { return sphere_; }
  const OrientationSearchSettings& settings() const { return settings_; }

  /// A histogram convolution centre: an icosphere vertex within a bin radius of the pitch range.
  struct Centre {
    std::uint32_t vertex;
    double yaw_deg, pitch_deg;    ///< the kernel's orientation (pitch clamped to the range)
    Vec3d axis;                   ///< its optical axis
  };
  const std::vector<Centre>& centres() const { return centres_; }
  /// Centre c's kernel (the bins whose centres its frustum holds): kernel_bins()[kernel_offsets()[c], kernel_offsets()[c + 1]).
  const std::vector<std::uint32_t>& kernel_offsets() const { return kernel_offset_; }
  const std::vector<std::uint32_t>& kernel_bins() const { return kernel_bins_; }

 private:
  OrientationSearchSettings settings_;
  OrientationGrid grid_;
  Icosphere sphere_;
  std::vector<Centre> centres_;
  std::vector<std::uint32_t> kernel_offset_, kernel_bins_;  ///< CSR: bins inside each centre's frustum
  std::vector<std::int32_t> centre_of_vertex_;             ///< -1 where a vertex is no centre
};

}  // namespace reconplan
