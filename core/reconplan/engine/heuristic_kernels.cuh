#pragma once
// Device side of a pairwise heuristic: one thread per sample (h) or per query (ray gain), calling
// the same RECONPLAN_HD loops and pair function as the CPU path. Included only by a plugin's own
// <name>_device.cu, so the kernels live in the plugin's library (device code is never linked
// across libraries).
#include <cstdint>
#include <string>

#include <cuda_runtime.h>

#include "reconplan/engine/heuristic_loops.h"
#include "reconplan/util/error.h"

namespace reconplan::device {

template <class Pair>
__global__ void sample_values_kernel(ObservationListsView lists, const std::uint32_t* samples,
                                     std::uint32_t num, float* h_out, Pair pair) {
  const std::uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= num) return;
  const std::uint32_t s = samples ? samples[k] : k;
  h_out[k] = list_value(lists.rays + lists.offset[s], lists.count[s], pair);
}

template <class Pair>
__global__ void ray_gains_kernel(ObservationListsView lists, const RayGainQuery* queries, std::uint32_t num,
                                 float* gain_out, Pair pair) {
  const std::uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= num) return;
  const RayGainQuery q = queries[k];
  gain_out[k] = ray_gain(lists.rays + lists.offset[q.sample], lists.count[q.sample], q.ray, pair);
}

inline void check_launch(const char* what) {
  const cudaError_t err = cudaGetLastError();
  if (err != cudaSuccess) {
    throw DeviceError(std::string(what) + ": kernel launch failed: " + cudaGetErrorString(err));
  }
}

inline constexpr unsigned kThreadsPerBlock = 128;

template <class Pair>
void launch_sample_values(const Pair& pair, const ObservationListsView& lists, const std::uint32_t* samples,
                          std::uint32_t num_samples, float* h_out, void* stream) {
  const std::uint32_t n = samples ? num_samples : lists.num_samples;
  if (n == 0) return;
  const unsigned blocks = (n + kThreadsPerBlock - 1) / kThreadsPerBlock;
  sample_values_kernel<Pair><<<blocks, kThreadsPerBlock, 0, static_cast<cudaStream_t>(stream)>>>(lists, samples, n,
                                                                                                 h_out, pair);
  check_launch("device_sample_values");
}

template <class Pair>
void launch_ray_gains(const Pair& pair, const ObservationListsView& lists, const RayGainQuery* queries,
                      std::uint32_t num_queries, float* gain_out, void* stream) {
  if (num_queries == 0) return;
  const unsigned blocks = (num_queries + kThreadsPerBlock - 1) / kThreadsPerBlock;
  ray_gains_kernel<Pair><<<blocks, kThreadsPerBlock, 0, static_cast<cudaStream_t>(stream)>>>(lists, queries,
                                                                                             num_queries, gain_out, pair);
  check_launch("device_ray_gains");
}

}  // namespace reconplan::device
