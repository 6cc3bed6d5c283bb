// smith2018's kernels: the shared one-thread-per-item kernels instantiated with its pair function.
#include "reconplan/engine/heuristic_kernels.cuh"
#include "smith2018_device.h"

namespace reconplan::smith2018 {

void device_sample_values(const Pair& pair, const ObservationListsView& lists, const std::uint32_t* samples,
                          std::uint32_t num_samples, float* h_out, void* stream) {
  device::launch_sample_values(pair, lists, samples, num_samples, h_out, stream);
}

void device_ray_gains(const Pair& pair, const ObservationListsView& lists, const RayGainQuery* queries,
                      std::uint32_t num_queries, float* gain_out, void* stream) {
  device::launch_ray_gains(pair, lists, queries, num_queries, gain_out, stream);
}

}  // namespace reconplan::smith2018
