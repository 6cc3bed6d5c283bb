#pragma once
// Launchers of the engine's state kernels (engine_kernels.cu): observation lists maintained in
// place on the device, h(s) bookkeeping, the objective, candidate gains grouped per candidate,
// and the removal ΔO of a view.
#include <cstdint>

#include <cuda_runtime.h>

#include "kernel_types.h"
#include "reconplan/engine/objective.h"
#include "reconplan/engine/observation.h"

namespace reconplan::cuda {

/// The observation lists on the device (ObservationListsView layout plus each list's capacity).
struct DeviceLists {
  ObservationRay* rays = nullptr;
  std::uint32_t* offset = nullptr;
  std::uint32_t* count = nullptr;
  std::uint32_t* capacity = nullptr;
  std::uint32_t num_samples = 0;

  ObservationListsView view() const { return {rays, offset, count, num_samples}; }
};

// --- adding rays: reserve a slot per query, (relocate if a list overflowed), write -----------------
/// slot[q] = count[s]++ for each query's sample; *overflow = 1 if a slot exceeds its capacity.
void launch_reserve_slots(const RayGainQuery* queries, std::uint32_t n, DeviceLists lists, std::uint32_t* slot,
                          std::uint32_t* overflow, cudaStream_t stream);
/// Copies every list's first min(count, old capacity) rays to new_rays at new_offset.
void launch_relocate_lists(DeviceLists old_lists, ObservationRay* new_rays, const std::uint32_t* new_offset,
                           cudaStream_t stream);
/// rays[offset[s] + slot[q]] = queries[q].ray; touched[s] += 1.
void launch_write_rays(const RayGainQuery* queries, std::uint32_t n, DeviceLists lists, const std::uint32_t* slot,
                       std::uint32_t* touched, cudaStream_t stream);

// --- removing views --------------------------------------------------------------------------------
/// Removes the rays of views with removed[view] != 0 from every list (order kept); touched[s] +=
/// the number of rays removed from s. With `out`, the removed rays are appended there as well
/// (*out_counter counts them all, the first `capacity` are written).
void launch_remove_views(DeviceLists lists, const std::uint8_t* removed, std::uint32_t num_views,
                         std::uint32_t* touched, RayGainQuery* out, std::uint32_t capacity, std::uint32_t* out_counter,
                         cudaStream_t stream);
/// Appends (sample, ray) for every ray of a view with removed[view] != 0; *counter counts them
/// all, but only the first `capacity` are written (the caller grows `out` and repeats if needed).
void launch_find_rays_of_views(DeviceLists lists, const std::uint8_t* removed, std::uint32_t num_views,
                               RayGainQuery* out, std::uint32_t capacity, std::uint32_t* counter, cudaStream_t stream);

// --- after a change --------------------------------------------------------------------------------
/// Incremental h: for each queries[k] whose sample changed by exactly one ray (touched == 1),
/// h += sign·delta_h[k] (the ray's pair terms, ray_gains computed with the other rays), or 0 if
/// fewer than two rays remain. Samples that changed by more rays are left to a recomputation.
void launch_apply_ray_changes(const RayGainQuery* queries, const float* delta_h, std::uint32_t n, float sign,
                              const std::uint32_t* touched, const std::uint32_t* count, float* h, cudaStream_t stream);
/// For each touched sample: sorts its list by view id (so h does not depend on thread timing),
/// clears its change count, and appends it to `dirty` if it changed by at least `min_changes`
/// rays (those whose h is recomputed from the list).
void launch_collect_touched(DeviceLists lists, std::uint32_t* touched, std::uint32_t min_changes, std::uint32_t* dirty,
                            std::uint32_t* dirty_count, cudaStream_t stream);
/// opened[s] = 1 for each (s, ray) of a view whose removal (pair terms delta_h) would take a
/// saturated sample below h_max.
void launch_mark_opened(const RayGainQuery* rays, const float* delta_h, std::uint32_t n, const float* h,
                        const std::uint32_t* count, float h_max, std::uint8_t* opened, cudaStream_t stream);
/// h[dirty[k]] = values[k].
void launch_scatter_values(const std::uint32_t* dirty, std::uint32_t n, const float* values, float* h,
                           cudaStream_t stream);
/// *sum += Σ fixed(sample_cost(h, count)); tallies[0] += samples with count 0, tallies[1] +=
/// samples with h >= h_max.
void launch_objective(const float* h, const std::uint32_t* count, std::uint32_t n, ObjectiveParams params,
                      long long* sum, std::uint32_t* tallies, cudaStream_t stream);

// --- candidates ------------------------------------------------------------------------------------
/// counts[candidate[q] - first] += 1.
void launch_count_per_candidate(const std::uint32_t* candidate, std::uint32_t n, std::uint32_t first,
                                std::uint32_t* counts, cudaStream_t stream);
/// begin = exclusive prefix sums of counts[0, n), and cursor = begin (group_gains' write
/// positions): on the device, so that grouping needs no read-back of the group sizes.
void launch_group_offsets(const std::uint32_t* counts, std::uint32_t n, std::uint32_t* begin, std::uint32_t* cursor,
                          cudaStream_t stream);
/// Where a candidate's moving view has a ray in the query's list: removal ray index[q] (or
/// kCandidateViewId) and that ray's pair terms delta_h[index[q]]. Both null: no moving views.
struct MovingRemoval {
  const std::uint32_t* index = nullptr;
  const float* delta_h = nullptr;
};

/// For each query: g = cost(h, n) − cost(h + Δh, n + 1), with h and n those without the moving
/// view where it sees the sample, and the unit direction camera → sample, written as 4 floats
/// (x, y, z, g) at grouped[cursor[candidate − first]++].
void launch_group_gains(const RayGainQuery* queries, const std::uint32_t* candidate, const float* delta_h,
                        std::uint32_t n, const float* h, const std::uint32_t* count, ObjectiveParams params,
                        DeviceSampleView samples, const DeviceCandidate* candidates, std::uint32_t first,
                        MovingRemoval removal, std::uint32_t* cursor, float* grouped, cudaStream_t stream);

// --- removal ΔO ------------------------------------------------------------------------------------
/// Appends (sample, ray of `view`) for every list holding a ray of `view`.
void launch_find_view_rays(DeviceLists lists, std::uint32_t view, RayGainQuery* out, std::uint32_t* counter,
                           cudaStream_t stream);
/// *sum += Σ fixed(cost(max(0, h − Δh), n − 1) − cost(h, n)).
void launch_removal_delta(const RayGainQuery* queries, const float* delta_h, std::uint32_t n, const float* h,
                          const std::uint32_t* count, ObjectiveParams params, long long* sum, cudaStream_t stream);

/// Runs a one-thread kernel and checks its result: throws DeviceError if the build has no code
/// the device can run.
void launch_device_probe();

}  // namespace reconplan::cuda
