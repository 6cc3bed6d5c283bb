#pragma once
// Launchers of the visibility kernels (visibility_kernels.cu): culling (candidate, cluster)
// pairs by reach and frustum, then one warp per pair testing facing, reach, frustum and
// occlusion for the cluster's samples and appending the visible ones as ray-gain queries.
#include <cstdint>

#include <cuda_runtime.h>

#include "bvh_traversal_types.h"
#include "kernel_types.h"
#include "reconplan/engine/observation.h"

namespace reconplan::cuda {

/// Appends every (candidate, cluster) pair whose cluster box lies within d_max of the candidate
/// (and, for use_frustum candidates, not wholly outside the frustum) to `items`. Pairs beyond
/// `capacity` are counted in *item_counter but not written: the caller compares and retries.
/// With items == nullptr it only counts, per candidate, into per_candidate[k] (k indexes the array).
/// Candidates [first, first + num_candidates) of the array are culled; items index the array.
void launch_cull_clusters(const DeviceCandidate* candidates, std::uint32_t first, std::uint32_t num_candidates,
                          const DeviceSampleView& samples, const VisibilityRules& rules, WorkItem* items,
                          std::uint32_t capacity, std::uint32_t* item_counter, std::uint32_t* per_candidate,
                          cudaStream_t stream);

/// open[c] = 1 if some sample of cluster c may pass the `only_open` filter: h < h_max, or
/// opened[s] (may be null) set by a moving view. Late in an optimization most clusters are
/// saturated: skipping them at the cull saves their work items, not only their rays.
void launch_mark_open_clusters(const DeviceSampleView& samples, const float* h, float h_max,
                               const std::uint8_t* opened, std::uint8_t* open, cudaStream_t stream);

/// Output of the trace kernel: one entry per visible (candidate, sample).
struct VisibleQueries {
  RayGainQuery* queries = nullptr;       ///< sample (internal index) and its observation ray
  std::uint32_t* candidate = nullptr;    ///< index into the candidate array
  std::uint32_t capacity = 0;            ///< must be >= 32 · number of items (never overflows)
  std::uint32_t* counter = nullptr;      ///< device counter of written entries
  unsigned long long* rays_traced = nullptr;  ///< device counter of occlusion rays cast
  // For candidates with a moving view: the view's ray in each visible sample's list, compacted
  // (removal[removal_index[slot]]; removal_index[slot] = kCandidateViewId where it has none).
  // Null when no candidate of the launch has a moving view.
  RayGainQuery* removal = nullptr;
  std::uint32_t* removal_index = nullptr;
  std::uint32_t* removal_counter = nullptr;
};

/// One warp per item: lane i handles sample first + i of the item's cluster.
void launch_trace_items(const WorkItem* items, std::uint32_t num_items, const DeviceCandidate* candidates,
                        const DeviceSampleView& samples, const DeviceBvhView& bvh, const VisibilityRules& rules,
                        const VisibleQueries& out, cudaStream_t stream);

/// Closest hits for arbitrary rays (rendering, tests). rays: 8 floats each (origin, t_min,
/// direction, t_max); hits: 4 words each (t as float bits, triangle, u, v as float bits).
void launch_closest_hits(const float* rays, std::uint32_t num_rays, const DeviceBvhView& bvh, std::uint32_t* hits,
                         cudaStream_t stream);

}  // namespace reconplan::cuda
