#pragma once
// Warp-aggregated append to a device counter, shared by the visibility and engine kernels.

#include <cstdint>

namespace reconplan::cuda {

/// One atomic per warp: returns this lane's slot (valid where `take`). All lanes must call it.
__device__ __forceinline__ std::uint32_t warp_append(bool take, std::uint32_t* counter) {
  const unsigned mask = __ballot_sync(0xffffffffu, take);
  const int lane = threadIdx.x & 31;
  std::uint32_t base = 0;
  if (mask != 0) {
    const int leader = __ffs(mask) - 1;
    if (lane == leader) base = atomicAdd(counter, static_cast<std::uint32_t>(__popc(mask)));
    base = __shfl_sync(0xffffffffu, base, leader);
  }
  return base + static_cast<std::uint32_t>(__popc(mask & ((1u << lane) - 1u)));
}

}  // namespace reconplan::cuda
