#include "engine_kernels.h"

#include <cub/block/block_scan.cuh>

#include "cuda_check.h"
#include "warp_append.cuh"

namespace reconplan::cuda {
namespace {

constexpr unsigned kThreads = 256;
constexpr unsigned kFullMask = 0xffffffffu;

unsigned blocks_for(std::uint32_t n) { return (n + kThreads - 1) / kThreads; }

__device__ __forceinline__ long long to_fixed(double v) { return __double2ll_rn(v * kFixedPointScale); }

/// Block-wide sum of one 64-bit value per thread, added to *out by thread 0.
__device__ void block_add(long long v, long long* out) {
  __shared__ long long partial[kThreads / 32];
  for (int o = 16; o > 0; o >>= 1) v += __shfl_down_sync(kFullMask, v, o);
  if ((threadIdx.x & 31) == 0) partial[threadIdx.x >> 5] = v;
  __syncthreads();
  if (threadIdx.x < 32) {
    v = threadIdx.x < blockDim.x / 32 ? partial[threadIdx.x] : 0;
    for (int o = 16; o > 0; o >>= 1) v += __shfl_down_sync(kFullMask, v, o);
    if (threadIdx.x == 0 && v != 0)
      atomicAdd(reinterpret_cast<unsigned long long*>(out), static_cast<unsigned long long>(v));
  }
}

__global__ void reserve_slots_kernel(const RayGainQuery* __restrict__ q, std::uint32_t n, DeviceLists lists,
                                     std::uint32_t* __restrict__ slot, std::uint32_t* overflow) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::uint32_t s = q[i].sample;
  const std::uint32_t k = atomicAdd(lists.count + s, 1u);
  slot[i] = k;
  if (k >= lists.capacity[s]) *overflow = 1u;
}

__global__ void relocate_lists_kernel(DeviceLists old_lists, ObservationRay* __restrict__ new_rays,
                                      const std::uint32_t* __restrict__ new_offset) {
  const std::uint32_t s = blockIdx.x * blockDim.x + threadIdx.x;
  if (s >= old_lists.num_samples) return;
  const std::uint32_t n = min(old_lists.count[s], old_lists.capacity[s]);
  const ObservationRay* from = old_lists.rays + old_lists.offset[s];
  ObservationRay* to = new_rays + new_offset[s];
  for (std::uint32_t k = 0; k < n; ++k) to[k] = from[k];
}

__global__ void write_rays_kernel(const RayGainQuery* __restrict__ q, std::uint32_t n, DeviceLists lists,
                                  const std::uint32_t* __restrict__ slot, std::uint32_t* __restrict__ touched) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::uint32_t s = q[i].sample;
  lists.rays[lists.offset[s] + slot[i]] = q[i].ray;
  atomicAdd(touched + s, 1u);
}

// List scans (removing and finding views' rays) give each sample a tile of kTile lanes that read
// its list together: consecutive lanes read consecutive rays (coalesced), where one thread per
// sample made every load hit a different list. Loops run to the warp's longest list so that
// ballots see the whole warp.
constexpr unsigned kTile = 8;

struct ListTile {
  std::uint32_t sample, sub, count, warp_max;
  unsigned tile_bits;  ///< this tile's lanes in a warp mask
  bool valid;
};

__device__ __forceinline__ ListTile list_tile(const DeviceLists& lists) {
  ListTile t;
  const std::uint32_t g = blockIdx.x * blockDim.x + threadIdx.x;
  t.sample = g / kTile;
  t.sub = g % kTile;
  t.valid = t.sample < lists.num_samples;
  t.count = t.valid ? lists.count[t.sample] : 0u;
  std::uint32_t m = t.count;
  for (int o = 16; o > 0; o >>= 1) m = max(m, __shfl_xor_sync(kFullMask, m, o));
  t.warp_max = m;
  t.tile_bits = ((1u << kTile) - 1u) << ((threadIdx.x & 31) / kTile * kTile);
  return t;
}

__global__ void remove_views_kernel(DeviceLists lists, const std::uint8_t* __restrict__ removed,
                                    std::uint32_t num_views, std::uint32_t* __restrict__ touched,
                                    RayGainQuery* __restrict__ out, std::uint32_t capacity,
                                    std::uint32_t* out_counter) {
  const ListTile t = list_tile(lists);
  ObservationRay* r = t.valid ? lists.rays + lists.offset[t.sample] : nullptr;
  const unsigned below = (1u << (threadIdx.x & 31)) - 1u;
  std::uint32_t kept = 0;
  for (std::uint32_t base = 0; base < t.warp_max; base += kTile) {
    const std::uint32_t k = base + t.sub;
    const bool valid = k < t.count;
    const ObservationRay ray = valid ? r[k] : ObservationRay{};
    const bool drop = valid && ray.view < num_views && removed[ray.view];
    const unsigned keep_mask = __ballot_sync(kFullMask, valid && !drop) & t.tile_bits;
    // In place: every write goes to a position at or before this chunk, whose rays the tile has
    // read already (the ballot orders the reads before the writes).
    if (valid && !drop) r[kept + __popc(keep_mask & below)] = ray;
    kept += __popc(keep_mask);
    if (out) {
      const std::uint32_t slot = warp_append(drop, out_counter);
      if (drop && slot < capacity) out[slot] = RayGainQuery{t.sample, ray};
    }
  }
  if (t.valid && t.sub == 0 && kept != t.count) {
    lists.count[t.sample] = kept;
    touched[t.sample] += t.count - kept;
  }
}

__global__ void collect_touched_kernel(DeviceLists lists, std::uint32_t* __restrict__ touched,
                                       std::uint32_t min_changes, std::uint32_t* __restrict__ dirty,
                                       std::uint32_t* dirty_count) {
  const std::uint32_t s = blockIdx.x * blockDim.x + threadIdx.x;
  const std::uint32_t changes = s < lists.num_samples ? touched[s] : 0u;
  const bool mine = changes >= min_changes;
  if (changes) {
    touched[s] = 0;
    ObservationRay* r = lists.rays + lists.offset[s];
    const std::uint32_t n = lists.count[s];
    for (std::uint32_t i = 1; i < n; ++i) {  // insertion sort: lists are short and nearly sorted
      const ObservationRay key = r[i];
      std::uint32_t j = i;
      while (j > 0 && r[j - 1].view > key.view) {
        r[j] = r[j - 1];
        --j;
      }
      r[j] = key;
    }
  }
  const unsigned mask = __ballot_sync(kFullMask, mine);
  if (mask == 0) return;
  const int lane = threadIdx.x & 31, leader = __ffs(mask) - 1;
  std::uint32_t base = 0;
  if (lane == leader) base = atomicAdd(dirty_count, static_cast<std::uint32_t>(__popc(mask)));
  base = __shfl_sync(kFullMask, base, leader);
  if (mine) dirty[base + __popc(mask & ((1u << lane) - 1u))] = s;
}

__global__ void apply_ray_changes_kernel(const RayGainQuery* __restrict__ q, const float* __restrict__ delta_h,
                                         std::uint32_t n, float sign, const std::uint32_t* __restrict__ touched,
                                         const std::uint32_t* __restrict__ count, float* __restrict__ h) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::uint32_t s = q[i].sample;
  if (touched[s] != 1) return;  // several rays changed: recomputed from the list instead
  h[s] = h_after_change(h[s], sign * delta_h[i], count[s]);
}

__global__ void find_rays_of_views_kernel(DeviceLists lists, const std::uint8_t* __restrict__ removed,
                                          std::uint32_t num_views, RayGainQuery* __restrict__ out,
                                          std::uint32_t capacity, std::uint32_t* counter) {
  const ListTile t = list_tile(lists);
  const ObservationRay* r = t.valid ? lists.rays + lists.offset[t.sample] : nullptr;
  for (std::uint32_t base = 0; base < t.warp_max; base += kTile) {
    const std::uint32_t k = base + t.sub;
    const ObservationRay ray = k < t.count ? r[k] : ObservationRay{};
    const bool take = k < t.count && ray.view < num_views && removed[ray.view];
    const std::uint32_t slot = warp_append(take, counter);
    if (take && slot < capacity) out[slot] = RayGainQuery{t.sample, ray};
  }
}

__global__ void mark_opened_kernel(const RayGainQuery* __restrict__ q, const float* __restrict__ delta_h,
                                   std::uint32_t n, const float* __restrict__ h,
                                   const std::uint32_t* __restrict__ count, float h_max,
                                   std::uint8_t* __restrict__ opened) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::uint32_t s = q[i].sample;
  if (!sample_is_open(h[s], h_max) && sample_is_open(state_without_view(h[s], count[s], delta_h[i]).h, h_max)) {
    opened[s] = 1;
  }
}

__global__ void scatter_values_kernel(const std::uint32_t* __restrict__ dirty, std::uint32_t n,
                                      const float* __restrict__ values, float* __restrict__ h) {
  const std::uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) h[dirty[k]] = values[k];
}

__global__ void objective_kernel(const float* __restrict__ h, const std::uint32_t* __restrict__ count,
                                 std::uint32_t n, ObjectiveParams params, long long* sum, std::uint32_t* tallies) {
  const std::uint32_t s = blockIdx.x * blockDim.x + threadIdx.x;
  long long v = 0;
  bool empty = false, saturated = false;
  if (s < n) {
    v = to_fixed(sample_cost(h[s], count[s], params));
    empty = count[s] == 0;
    saturated = h[s] >= params.h_max;
  }
  const unsigned mask = __ballot_sync(kFullMask, empty), full = __ballot_sync(kFullMask, saturated);
  if ((threadIdx.x & 31) == 0 && mask) atomicAdd(tallies, static_cast<std::uint32_t>(__popc(mask)));
  if ((threadIdx.x & 31) == 0 && full) atomicAdd(tallies + 1, static_cast<std::uint32_t>(__popc(full)));
  block_add(v, sum);
}

/// Reserves one slot per lane in counter[key] with one atomic per distinct key of the warp: the
/// queries of a candidate lie in runs (each traced warp appends one candidate's samples), and one
/// atomic per query on a few counters serialises. All lanes must call it; invalid ones pass
/// kNoKey. Returns the lane's slot (counter's old value plus its rank among equal keys).
constexpr std::uint32_t kNoKey = 0xffffffffu;
__device__ __forceinline__ std::uint32_t append_by_key(std::uint32_t key, std::uint32_t* counters) {
  const unsigned peers = __match_any_sync(kFullMask, key);
  const int lane = threadIdx.x & 31, leader = __ffs(peers) - 1;
  std::uint32_t base = 0;
  if (lane == leader && key != kNoKey) base = atomicAdd(counters + key, static_cast<std::uint32_t>(__popc(peers)));
  base = __shfl_sync(kFullMask, base, leader);
  return base + static_cast<std::uint32_t>(__popc(peers & ((1u << lane) - 1u)));
}

__global__ void count_per_candidate_kernel(const std::uint32_t* __restrict__ candidate, std::uint32_t n,
                                           std::uint32_t first, std::uint32_t* __restrict__ counts) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  append_by_key(i < n ? candidate[i] - first : kNoKey, counts);
}

constexpr unsigned kScanThreads = 1024;

/// One block: each thread scans a contiguous chunk, the block scans the chunk sums.
__global__ void __launch_bounds__(kScanThreads) group_offsets_kernel(const std::uint32_t* __restrict__ counts,
                                                                    std::uint32_t n, std::uint32_t* __restrict__ begin,
                                                                    std::uint32_t* __restrict__ cursor) {
  using BlockScan = cub::BlockScan<std::uint32_t, kScanThreads>;
  __shared__ typename BlockScan::TempStorage temp;
  const std::uint32_t chunk = (n + kScanThreads - 1) / kScanThreads;
  const std::uint32_t lo = min(n, threadIdx.x * chunk), hi = min(n, lo + chunk);
  std::uint32_t sum = 0;
  for (std::uint32_t i = lo; i < hi; ++i) sum += counts[i];
  std::uint32_t offset = 0;
  BlockScan(temp).ExclusiveSum(sum, offset);
  for (std::uint32_t i = lo; i < hi; ++i) {
    begin[i] = offset;
    cursor[i] = offset;
    offset += counts[i];
  }
}

__global__ void group_gains_kernel(const RayGainQuery* __restrict__ q, const std::uint32_t* __restrict__ candidate,
                                   const float* __restrict__ delta_h, std::uint32_t n, const float* __restrict__ h,
                                   const std::uint32_t* __restrict__ count, ObjectiveParams params,
                                   DeviceSampleView samples, const DeviceCandidate* __restrict__ candidates,
                                   std::uint32_t first, MovingRemoval removal, std::uint32_t* __restrict__ cursor,
                                   float4* __restrict__ grouped) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  const std::uint32_t slot = append_by_key(i < n ? candidate[i] - first : kNoKey, cursor);
  if (i >= n) return;
  const std::uint32_t s = q[i].sample, k = candidate[i];
  SampleState state{h[s], count[s]};
  if (removal.index && removal.index[i] != kCandidateViewId) {  // the state without the moving view
    state = state_without_view(state.h, state.count, removal.delta_h[removal.index[i]]);
  }
  const float g = addition_gain(state.h, state.count, delta_h[i], params);
  const float4 p = __ldg(reinterpret_cast<const float4*>(samples.position) + s);
  const DeviceCandidate& cand = candidates[k];
  const float inv = 1.0f / q[i].ray.distance_m;
  const float4 out = make_float4((p.x - cand.position[0]) * inv, (p.y - cand.position[1]) * inv,
                                 (p.z - cand.position[2]) * inv, g);
  grouped[slot] = out;
}

__global__ void find_view_rays_kernel(DeviceLists lists, std::uint32_t view, RayGainQuery* __restrict__ out,
                                      std::uint32_t* counter) {
  const std::uint32_t s = blockIdx.x * blockDim.x + threadIdx.x;
  bool found = false;
  ObservationRay ray{};
  if (s < lists.num_samples) {
    const ObservationRay* r = lists.rays + lists.offset[s];
    for (std::uint32_t k = 0, n = lists.count[s]; k < n; ++k) {
      if (r[k].view == view) {
        ray = r[k];
        found = true;
        break;
      }
    }
  }
  const unsigned mask = __ballot_sync(kFullMask, found);
  if (mask == 0) return;
  const int lane = threadIdx.x & 31, leader = __ffs(mask) - 1;
  std::uint32_t base = 0;
  if (lane == leader) base = atomicAdd(counter, static_cast<std::uint32_t>(__popc(mask)));
  base = __shfl_sync(kFullMask, base, leader);
  if (found) out[base + __popc(mask & ((1u << lane) - 1u))] = RayGainQuery{s, ray};
}

__global__ void removal_delta_kernel(const RayGainQuery* __restrict__ q, const float* __restrict__ delta_h,
                                     std::uint32_t n, const float* __restrict__ h, const std::uint32_t* __restrict__ count,
                                     ObjectiveParams params, long long* sum) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  long long v = 0;
  if (i < n) {
    const std::uint32_t s = q[i].sample;
    v = to_fixed(removal_change(h[s], count[s], delta_h[i], params));
  }
  block_add(v, sum);
}

__global__ void probe_kernel(std::uint32_t* out) { *out = 0x5eedu; }

}  // namespace

void launch_device_probe() {
  std::uint32_t* d = static_cast<std::uint32_t*>(device_allocate(sizeof(std::uint32_t), "the device probe"));
  probe_kernel<<<1, 1>>>(d);
  cudaError_t error = cudaGetLastError();
  std::uint32_t value = 0;
  if (error == cudaSuccess) error = cudaMemcpy(&value, d, sizeof value, cudaMemcpyDeviceToHost);
  cudaFree(d);
  check_cuda(error, "running a probe kernel");
  if (value != 0x5eedu) check_cuda(cudaErrorLaunchFailure, "running a probe kernel");
}

void launch_reserve_slots(const RayGainQuery* queries, std::uint32_t n, DeviceLists lists, std::uint32_t* slot,
                          std::uint32_t* overflow, cudaStream_t stream) {
  if (!n) return;
  reserve_slots_kernel<<<blocks_for(n), kThreads, 0, stream>>>(queries, n, lists, slot, overflow);
  check_launch("reserve_slots_kernel");
}

void launch_relocate_lists(DeviceLists old_lists, ObservationRay* new_rays, const std::uint32_t* new_offset,
                           cudaStream_t stream) {
  if (!old_lists.num_samples) return;
  relocate_lists_kernel<<<blocks_for(old_lists.num_samples), kThreads, 0, stream>>>(old_lists, new_rays, new_offset);
  check_launch("relocate_lists_kernel");
}

void launch_write_rays(const RayGainQuery* queries, std::uint32_t n, DeviceLists lists, const std::uint32_t* slot,
                       std::uint32_t* touched, cudaStream_t stream) {
  if (!n) return;
  write_rays_kernel<<<blocks_for(n), kThreads, 0, stream>>>(queries, n, lists, slot, touched);
  check_launch("write_rays_kernel");
}

void launch_remove_views(DeviceLists lists, const std::uint8_t* removed, std::uint32_t num_views,
                         std::uint32_t* touched, RayGainQuery* out, std::uint32_t capacity, std::uint32_t* out_counter,
                         cudaStream_t stream) {
  if (!lists.num_samples) return;
  remove_views_kernel<<<blocks_for(lists.num_samples * kTile), kThreads, 0, stream>>>(
      lists, removed, num_views, touched, out, capacity, out_counter);
  check_launch("remove_views_kernel");
}

void launch_collect_touched(DeviceLists lists, std::uint32_t* touched, std::uint32_t min_changes, std::uint32_t* dirty,
                            std::uint32_t* dirty_count, cudaStream_t stream) {
  if (!lists.num_samples) return;
  collect_touched_kernel<<<blocks_for(lists.num_samples), kThreads, 0, stream>>>(lists, touched, min_changes, dirty,
                                                                                dirty_count);
  check_launch("collect_touched_kernel");
}

void launch_apply_ray_changes(const RayGainQuery* queries, const float* delta_h, std::uint32_t n, float sign,
                              const std::uint32_t* touched, const std::uint32_t* count, float* h, cudaStream_t stream) {
  if (!n) return;
  apply_ray_changes_kernel<<<blocks_for(n), kThreads, 0, stream>>>(queries, delta_h, n, sign, touched, count, h);
  check_launch("apply_ray_changes_kernel");
}

void launch_find_rays_of_views(DeviceLists lists, const std::uint8_t* removed, std::uint32_t num_views,
                               RayGainQuery* out, std::uint32_t capacity, std::uint32_t* counter, cudaStream_t stream) {
  if (!lists.num_samples) return;
  find_rays_of_views_kernel<<<blocks_for(lists.num_samples * kTile), kThreads, 0, stream>>>(lists, removed, num_views,
                                                                                           out, capacity, counter);
  check_launch("find_rays_of_views_kernel");
}

void launch_mark_opened(const RayGainQuery* rays, const float* delta_h, std::uint32_t n, const float* h,
                        const std::uint32_t* count, float h_max, std::uint8_t* opened, cudaStream_t stream) {
  if (!n) return;
  mark_opened_kernel<<<blocks_for(n), kThreads, 0, stream>>>(rays, delta_h, n, h, count, h_max, opened);
  check_launch("mark_opened_kernel");
}

void launch_scatter_values(const std::uint32_t* dirty, std::uint32_t n, const float* values, float* h,
                           cudaStream_t stream) {
  if (!n) return;
  scatter_values_kernel<<<blocks_for(n), kThreads, 0, stream>>>(dirty, n, values, h);
  check_launch("scatter_values_kernel");
}

void launch_objective(const float* h, const std::uint32_t* count, std::uint32_t n, ObjectiveParams params,
                      long long* sum, std::uint32_t* tallies, cudaStream_t stream) {
  if (!n) return;
  objective_kernel<<<blocks_for(n), kThreads, 0, stream>>>(h, count, n, params, sum, tallies);
  check_launch("objective_kernel");
}

void launch_count_per_candidate(const std::uint32_t* candidate, std::uint32_t n, std::uint32_t first,
                                std::uint32_t* counts, cudaStream_t stream) {
  if (!n) return;
  count_per_candidate_kernel<<<blocks_for(n), kThreads, 0, stream>>>(candidate, n, first, counts);
  check_launch("count_per_candidate_kernel");
}

void launch_group_offsets(const std::uint32_t* counts, std::uint32_t n, std::uint32_t* begin, std::uint32_t* cursor,
                          cudaStream_t stream) {
  if (!n) return;
  group_offsets_kernel<<<1, kScanThreads, 0, stream>>>(counts, n, begin, cursor);
  check_launch("group_offsets_kernel");
}

void launch_group_gains(const RayGainQuery* queries, const std::uint32_t* candidate, const float* delta_h,
                        std::uint32_t n, const float* h, const std::uint32_t* count, ObjectiveParams params,
                        DeviceSampleView samples, const DeviceCandidate* candidates, std::uint32_t first,
                        MovingRemoval removal, std::uint32_t* cursor, float* grouped, cudaStream_t stream) {
  if (!n) return;
  group_gains_kernel<<<blocks_for(n), kThreads, 0, stream>>>(queries, candidate, delta_h, n, h, count, params,
                                                             samples, candidates, first, removal, cursor,
                                                             reinterpret_cast<float4*>(grouped));
  check_launch("group_gains_kernel");
}

void launch_find_view_rays(DeviceLists lists, std::uint32_t view, RayGainQuery* out, std::uint32_t* counter,
                           cudaStream_t stream) {
  if (!lists.num_samples) return;
  find_view_rays_kernel<<<blocks_for(lists.num_samples), kThreads, 0, stream>>>(lists, view, out, counter);
  check_launch("find_view_rays_kernel");
}

void launch_removal_delta(const RayGainQuery* queries, const float* delta_h, std::uint32_t n, const float* h,
                          const std::uint32_t* count, ObjectiveParams params, long long* sum, cudaStream_t stream) {
  if (!n) return;
  removal_delta_kernel<<<blocks_for(n), kThreads, 0, stream>>>(queries, delta_h, n, h, count, params, sum);
  check_launch("removal_delta_kernel");
}

}  // namespace reconplan::cuda
