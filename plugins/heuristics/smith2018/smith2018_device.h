#pragma once
// Device entry points of smith2018 (defined in smith2018_device.cu, built only with nvcc).
#include <cstdint>

#include "smith2018_math.h"

namespace reconplan::smith2018 {
void device_sample_values(const Pair& pair, const ObservationListsView& lists, const std::uint32_t* samples,
                          std::uint32_t num_samples, float* h_out, void* stream);
void device_ray_gains(const Pair& pair, const ObservationListsView& lists, const RayGainQuery* queries,
                      std::uint32_t num_queries, float* gain_out, void* stream);
}  // namespace reconplan::smith2018
