#include "visibility_kernels.h"

#include "cuda_check.h"
#include "warp_append.cuh"
#include "visibility_rules.cuh"

namespace reconplan::cuda {
namespace {

constexpr unsigned kFullMask = 0xffffffffu;

/// min over the box of n · (x − c) > 0: the box lies wholly on the outer side of the plane.
__device__ __forceinline__ bool box_outside_plane(const float4 lo, const float4 hi, float nx, float ny, float nz,
                                                  const float* c) {
  const float m = nx * ((nx >= 0.0f ? lo.x : hi.x) - c[0]) + ny * ((ny >= 0.0f ? lo.y : hi.y) - c[1]) +
                  nz * ((nz >= 0.0f ? lo.z : hi.z) - c[2]);
  return m > 0.0f;
}

__device__ bool cluster_may_be_visible(const float4 lo, const float4 hi, const DeviceCandidate& c,
                                       const VisibilityRules& rules) {
  const float dx = fmaxf(fmaxf(lo.x - c.position[0], c.position[0] - hi.x), 0.0f);
  const float dy = fmaxf(fmaxf(lo.y - c.position[1], c.position[1] - hi.y), 0.0f);
  const float dz = fmaxf(fmaxf(lo.z - c.position[2], c.position[2] - hi.z), 0.0f);
  // A little slack: the per-sample test decides, the box test must never drop a visible sample.
  const float reach = rules.limits.max_distance_m * 1.0001f + 1e-4f;
  if (dx * dx + dy * dy + dz * dz > reach * reach) return false;
  if (!c.region.use_frustum) return true;
  const CameraRotation& R = c.region.rotation;
  const float tw = rules.limits.frustum.tan_half_width * 1.0001f, th = rules.limits.frustum.tan_half_height * 1.0001f;
  // Side planes in camera coordinates (±1, 0, −tw), (0, ±1, −th), turned into world normals with
  // the transpose of the rotation. (The image plane is not used: the side planes already bound
  // the frustum's cone.)
  for (int sign = -1; sign <= 1; sign += 2) {
    const float s = static_cast<float>(sign);
    if (box_outside_plane(lo, hi, s * R.right[0] - tw * R.forward[0], s * R.right[1] - tw * R.forward[1],
                          s * R.right[2] - tw * R.forward[2], c.position))
      return false;
    if (box_outside_plane(lo, hi, s * R.down[0] - th * R.forward[0], s * R.down[1] - th * R.forward[1],
                          s * R.down[2] - th * R.forward[2], c.position))
      return false;
  }
  return true;
}

__global__ void cull_clusters_kernel(const DeviceCandidate* __restrict__ candidates, std::uint32_t candidate_base,
                                     DeviceSampleView samples, VisibilityRules rules, WorkItem* __restrict__ items,
                                     std::uint32_t capacity, std::uint32_t* item_counter,
                                     std::uint32_t* __restrict__ per_candidate) {
  const std::uint32_t cluster = blockIdx.x * blockDim.x + threadIdx.x;
  const std::uint32_t k = candidate_base + blockIdx.y;
  const DeviceCandidate c = candidates[k];
  bool take = false;
  if (cluster < samples.num_clusters) {
    const float4 lo = load_float4(samples.cluster_lo, cluster);
    const float4 hi = load_float4(samples.cluster_hi, cluster);
    take = !(c.only_open && rules.open_clusters && !rules.open_clusters[cluster]) &&
           cluster_may_be_visible(lo, hi, c, rules);
  }
  if (!items) {  // counting pass: one atomic per warp (a warp shares its candidate)
    const unsigned mask = __ballot_sync(kFullMask, take);
    if ((threadIdx.x & 31) == 0 && mask) atomicAdd(per_candidate + k, static_cast<std::uint32_t>(__popc(mask)));
    return;
  }
  const std::uint32_t slot = warp_append(take, item_counter);
  if (take && slot < capacity) items[slot] = WorkItem{k, cluster};
}

__global__ void mark_open_clusters_kernel(DeviceSampleView samples, const float* __restrict__ h, float h_max,
                                          const std::uint8_t* __restrict__ opened, std::uint8_t* __restrict__ open) {
  const std::uint32_t cluster = blockIdx.x * blockDim.x + threadIdx.x;
  if (cluster >= samples.num_clusters) return;
  const std::uint32_t first = __float_as_uint(load_float4(samples.cluster_lo, cluster).w);
  const std::uint32_t count = __float_as_uint(load_float4(samples.cluster_hi, cluster).w);
  bool any = false;
  for (std::uint32_t s = first; s < first + count && !any; ++s) {
    any = __ldg(h + s) < h_max || (opened && opened[s]);
  }
  open[cluster] = any ? 1 : 0;
}

__global__ void __launch_bounds__(256) trace_items_kernel(const WorkItem* __restrict__ items, std::uint32_t num_items,
                                                          const DeviceCandidate* __restrict__ candidates,
                                                          DeviceSampleView samples, DeviceBvhView bvh,
                                                          VisibilityRules rules, VisibleQueries out) {
  const std::uint32_t lane = threadIdx.x & 31;
  const std::uint32_t warp = (blockIdx.x * blockDim.x + threadIdx.x) >> 5;
  const std::uint32_t num_warps = (gridDim.x * blockDim.x) >> 5;
  std::uint32_t traced = 0;
  for (std::uint32_t i = warp; i < num_items; i += num_warps) {
    const WorkItem item = items[i];
    const DeviceCandidate c = candidates[item.candidate];
    const float4 lo = load_float4(samples.cluster_lo, item.cluster);
    const float4 hi = load_float4(samples.cluster_hi, item.cluster);
    const std::uint32_t first = __float_as_uint(lo.w), count = __float_as_uint(hi.w);
    bool visible = false;
    float4 p{}, n{};
    if (lane < count) {
      const std::uint32_t s = first + lane;
      p = load_float4(samples.position, s);
      n = load_float4(samples.normal, s);
      float dist;
      if (sample_passes_filter(s, p, n, c, rules, dist)) {
        ++traced;
        visible = !bvh_occluded(bvh, occlusion_segment(p, dist, c, rules));
      }
    }
    const std::uint32_t slot = warp_append(visible, out.counter);
    if (visible && slot < out.capacity) {
      const float pp[3] = {p.x, p.y, p.z}, nn[3] = {n.x, n.y, n.z};
      RayGainQuery q;
      q.sample = first + lane;
      q.ray = make_observation_ray(pp, nn, c.position, c.view_id);
      out.queries[slot] = q;
      out.candidate[slot] = item.candidate;
    }
    if (out.removal) {
      int at = -1;
      if (visible && slot < out.capacity && c.moving_view != kCandidateViewId) {
        at = find_view_ray(rules.lists, first + lane, c.moving_view);
      }
      const std::uint32_t removal_slot = warp_append(at >= 0, out.removal_counter);
      if (visible && slot < out.capacity) {
        out.removal_index[slot] = at >= 0 ? removal_slot : kCandidateViewId;
        if (at >= 0) {
          const std::uint32_t s = first + lane;
          out.removal[removal_slot] = RayGainQuery{s, rules.lists.rays[rules.lists.offset[s] + at]};
        }
      }
    }
  }
  // One 64-bit atomic per warp for the ray statistics.
  for (int offset = 16; offset > 0; offset >>= 1) traced += __shfl_down_sync(kFullMask, traced, offset);
  if (lane == 0 && traced) atomicAdd(out.rays_traced, static_cast<unsigned long long>(traced));
}

__global__ void closest_hits_kernel(const float* __restrict__ rays, std::uint32_t num_rays, DeviceBvhView bvh,
                                    std::uint32_t* __restrict__ hits) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= num_rays) return;
  const float* r = rays + 8 * static_cast<std::size_t>(i);
  TraversalRay ray{r[0], r[1], r[2], r[4], r[5], r[6], r[3], r[7]};
  const DeviceHit h = bvh_closest_hit(bvh, ray);
  std::uint32_t* o = hits + 4 * static_cast<std::size_t>(i);
  o[0] = __float_as_uint(h.t);
  o[1] = h.triangle;
  o[2] = __float_as_uint(h.u);
  o[3] = __float_as_uint(h.v);
}

}  // namespace

void launch_cull_clusters(const DeviceCandidate* candidates, std::uint32_t first, std::uint32_t num_candidates,
                          const DeviceSampleView& samples, const VisibilityRules& rules, WorkItem* items,
                          std::uint32_t capacity, std::uint32_t* item_counter, std::uint32_t* per_candidate,
                          cudaStream_t stream) {
  if (num_candidates == 0 || samples.num_clusters == 0) return;
  constexpr std::uint32_t kThreads = 256;
  constexpr std::uint32_t kMaxGridY = 65535;
  const std::uint32_t blocks_x = (samples.num_clusters + kThreads - 1) / kThreads;
  for (std::uint32_t base = 0; base < num_candidates; base += kMaxGridY) {
    const std::uint32_t n = std::min(kMaxGridY, num_candidates - base);
    cull_clusters_kernel<<<dim3(blocks_x, n), kThreads, 0, stream>>>(candidates, first + base, samples, rules, items,
                                                                      capacity, item_counter, per_candidate);
    check_launch("cull_clusters_kernel");
  }
}

void launch_mark_open_clusters(const DeviceSampleView& samples, const float* h, float h_max,
                               const std::uint8_t* opened, std::uint8_t* open, cudaStream_t stream) {
  if (samples.num_clusters == 0) return;
  constexpr std::uint32_t kThreads = 256;
  mark_open_clusters_kernel<<<(samples.num_clusters + kThreads - 1) / kThreads, kThreads, 0, stream>>>(
      samples, h, h_max, opened, open);
  check_launch("mark_open_clusters_kernel");
}

void launch_trace_items(const WorkItem* items, std::uint32_t num_items, const DeviceCandidate* candidates,
                        const DeviceSampleView& samples, const DeviceBvhView& bvh, const VisibilityRules& rules,
                        const VisibleQueries& out, cudaStream_t stream) {
  if (num_items == 0) return;
  constexpr std::uint32_t kThreads = 256;
  // Enough resident warps to hide latency; each loops over items.
  int device = 0, sms = 0;
  check_cuda(cudaGetDevice(&device), "cudaGetDevice");
  check_cuda(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device), "cudaDeviceGetAttribute");
  const std::uint32_t wanted = (num_items + kThreads / 32 - 1) / (kThreads / 32);
  const std::uint32_t blocks = std::min<std::uint32_t>(wanted, static_cast<std::uint32_t>(sms) * 8);
  trace_items_kernel<<<blocks, kThreads, 0, stream>>>(items, num_items, candidates, samples, bvh, rules, out);
  check_launch("trace_items_kernel");
}

void launch_closest_hits(const float* rays, std::uint32_t num_rays, const DeviceBvhView& bvh, std::uint32_t* hits,
                         cudaStream_t stream) {
  if (num_rays == 0) return;
  constexpr std::uint32_t kThreads = 128;
  closest_hits_kernel<<<(num_rays + kThreads - 1) / kThreads, kThreads, 0, stream>>>(rays, num_rays, bvh, hits);
  check_launch("closest_hits_kernel");
}

}  // namespace reconplan::cuda
