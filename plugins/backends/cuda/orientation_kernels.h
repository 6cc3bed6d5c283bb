#pragma once
// The orientation search of engine/orientation_search.h on the device: one thread block per
// candidate runs the same steps (spherical histogram on the icosphere, convolution with the
// frustum kernels, the best separated peaks, refinement on the yaw × pitch grid, exact final
// sum). Sums are 64-bit fixed point, so results do not depend on the order of the samples.
// Included by .cu files, so C++17 (the project compiles device code as C++17).
#include <cstddef>
#include <cstdint>

#include <cuda_runtime.h>

#include "kernel_types.h"
#include "reconplan/engine/orientation_grid.h"
#include "reconplan/engine/orientation_rules.h"

namespace reconplan::cuda {

/// The search's tables on the device (built by DeviceOrientationTables, orientation_tables.h).
struct OrientationTablesView {
  // icosphere
  IcosphereView sphere;               ///< binning cube map and vertex adjacency (Icosphere::view)
  std::uint32_t num_bins;
  // convolution kernels
  const std::uint32_t* centre_vertex;
  const double* centre_yaw_deg;
  const double* centre_pitch_deg;
  const std::uint32_t* kernel_offset;
  const std::uint32_t* kernel_bins;
  std::uint32_t num_centres;
  // the yaw × pitch grid, cell j · num_yaw + i: camera_rotation (9 floats, rows right, down,
  // forward) and forward axis (3 doubles) of (yaw_deg(i), pitch_deg(j)), computed on the host with
  // the same functions as the cpu backend; cos of each pitch row
  const float* grid_rotation;
  const double* grid_forward;
  const double* pitch_cos;
  const double* centre_axis;          ///< 3 doubles per centre: forward of its (yaw, pitch)
  // grid and settings
  OrientationGrid grid;
  FrustumShape frustum;
  double half_diagonal_rad;
  int num_peaks, refine_steps;
};

/// Dynamic shared memory the search kernel needs per block.
std::size_t orientation_search_shared_bytes(const OrientationTablesView& tables);

/// Per candidate: the orientation to evaluate exactly (search = 0) or to search (search = 1).
struct OrientationRequest {
  std::uint32_t search;
  float yaw_deg, pitch_deg;          ///< used when search = 0
  CameraRotation rotation;           ///< camera_rotation of (yaw, pitch) when search = 0
};

struct OrientationResult {
  std::int32_t yaw_index, pitch_index;  ///< the grid orientation chosen (search = 1 only)
  long long gain_fixed;                 ///< Σ g in the frustum, fixed point (kFixedPointScale)
  std::uint32_t count;                  ///< samples in the frustum
  std::uint32_t pad;
};

/// grouped: 4 floats (direction camera → sample, gain) per sample, candidate k's samples at
/// [begin[k], begin[k] + count[k]); scratch: as many float4 entries as grouped.
void launch_orientation_search(const OrientationTablesView& tables, const OrientationRequest* requests,
                               std::uint32_t num_candidates, const std::uint32_t* begin, const std::uint32_t* count,
                               const float* grouped, float* scratch, OrientationResult* results, cudaStream_t stream);

}  // namespace reconplan::cuda
