#pragma once
// Launchers of the engine's state kernels (engine_kernels.cu): observation lists maintained in
// place on the device, h(s) bookkeeping, the objective, candidate gains grouped per candidate,
// and the removal ΔO of a view.
#include <cstdint>

#include <cuda_runtime.h>

#include "device_types.h"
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
/// rays[offset[s] + slot[q]] = queries[q].ray; marks s touched.
void launch_write_rays(const RayGainQuery* queries, std::uint32_t n, DeviceLists lists, const std::uint32_t* slot,
                       std::uint8_t* touched, cudaStream_t stream);

// --- removing views --------------------------------------------------------------------------------
/// Removes the rays of views with removed[view] != 0 from every list (order kept); marks touched.
void launch_remove_views(DeviceLists lists, const std::uint8_t* removed, std::uint32_t num_views,
                         std::uint8_t* touched, cudaStream_t stream);

// --- after a change --------------------------------------------------------------------------------
/// For each touched sample: sorts its list by view id (so h does not depend on thread timing),
/// clears the mark and appends the sample to `dirty`.
void launch_collect_touched(DeviceLists lists, std::uint8_t* touched, std::uint32_t* dirty,
                            std::uint32_t* dirty_count, cudaStream_t stream);
/// h[dirty[k]] = values[k].
void launch_scatter_values(const std::uint32_t* dirty, std::uint32_t n, const float* values, float* h,
                           cudaStream_t stream);
/// *sum += Σ fixed(sample_cost(h, count)) and *unseen += number of samples with count 0.
void launch_objective(const float* h, const std::uint32_t* count, std::uint32_t n, ObjectiveParams params,
                      long long* sum, std::uint32_t* unseen, cudaStream_t stream);

// --- candidates ------------------------------------------------------------------------------------
/// counts[candidate[q] - first] += 1.
void launch_count_per_candidate(const std::uint32_t* candidate, std::uint32_t n, std::uint32_t first,
                                std::uint32_t* counts, cudaStream_t stream);
/// For each query: g = cost(h, n) − cost(h + Δh, n + 1) and the unit direction camera → sample,
/// written as 4 floats (x, y, z, g) at grouped[cursor[candidate − first]++].
void launch_group_gains(const RayGainQuery* queries, const std::uint32_t* candidate, const float* delta_h,
                        std::uint32_t n, const float* h, const std::uint32_t* count, ObjectiveParams params,
                        DeviceSampleView samples, const DeviceCandidate* candidates, std::uint32_t first,
                        std::uint32_t* cursor, float* grouped, cudaStream_t stream);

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
