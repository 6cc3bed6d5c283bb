#pragma once
// The orientation search's tables on the device: those of an OrientationSearch (its icosphere,
// centres, kernels, grid and settings), uploaded (orientation_tables.cpp).
#include <cstdint>

#include "device_buffer.h"
#include "orientation_kernels.h"
#include "reconplan/engine/orientation_search.h"

namespace reconplan::cuda {

class DeviceOrientationTables {
 public:
  explicit DeviceOrientationTables(const OrientationSearch& search);
  const OrientationTablesView& view() const { return view_; }

 private:
  DeviceBuffer<float> grid_rotation_;
  DeviceBuffer<double> centre_yaw_, centre_pitch_, grid_forward_, pitch_cos_, centre_axis_;
  DeviceBuffer<std::uint32_t> cube_, neighbour_offset_, neighbours_, centre_vertex_, kernel_offset_, kernel_bins_;
  OrientationTablesView view_{};
};

}  // namespace reconplan::cuda
