#pragma once
// Runs the visibility kernels for a device array of candidates in memory-bounded groups: a
// counting cull gives each candidate's number of (candidate, cluster) work items; consecutive
// candidates are grouped so that a group's visible samples surely fit the query buffer (32 per
// item at most); each group is culled and traced and handed whole to a callback, so that the
// callback sees all visible samples of each of its candidates at once.
#include <cstdint>
#include <functional>
#include <vector>

#include <cuda_runtime.h>

#include "device_buffer.h"
#include "device_scene.h"
#include "sync_profile.h"
#include "visibility_kernels.h"

namespace reconplan::cuda {

/// One traced group: device pointers valid during the callback; candidate indices index the
/// whole candidate array, and the group holds candidates [first_candidate, first_candidate + n).
struct VisibleGroup {
  const RayGainQuery* queries;
  const std::uint32_t* candidate;
  std::uint32_t num_queries;
  std::uint32_t first_candidate;
  std::uint32_t num_candidates;
  // With moving views (run(..., with_removal = true)): see VisibleQueries; null otherwise.
  const RayGainQuery* removal = nullptr;
  const std::uint32_t* removal_index = nullptr;
  std::uint32_t num_removal = 0;
};

class VisibilityPass {
 public:
  /// `max_queries` bounds the query buffer (24 bytes each) and thereby the memory of one group;
  /// it grows only if a single candidate needs more.
  VisibilityPass(const DeviceScene& scene, std::uint32_t max_queries, SyncProfile& profile);

  /// Calls fn(group) for every group in candidate order. fn enqueues its work on `stream`; the
  /// buffers are reused after it returns, which is safe because all work is on that stream.
  /// `with_removal`: some candidate has a moving view, so its rays in the visible samples' lists
  /// are reported too.
  void run(const DeviceCandidate* candidates, std::uint32_t num_candidates, const VisibilityRules& rules,
           cudaStream_t stream, const std::function<void(const VisibleGroup&)>& fn, bool with_removal = false);

  unsigned long long rays_traced() const { return rays_traced_; }

 private:
  const DeviceScene& scene_;
  SyncProfile& profile_;
  DeviceBuffer<WorkItem> items_;
  DeviceBuffer<RayGainQuery> queries_;
  DeviceBuffer<std::uint32_t> query_candidate_;
  DeviceBuffer<std::uint32_t> per_candidate_;
  DeviceBuffer<RayGainQuery> removal_;
  DeviceBuffer<std::uint32_t> removal_index_;
  DeviceBuffer<std::uint32_t> counters_;           ///< [0] items, [1] queries, [2] removal rays
  DeviceBuffer<unsigned long long> rays_counter_;
  std::vector<std::uint32_t> host_counts_;
  unsigned long long rays_traced_ = 0;
};

}  // namespace reconplan::cuda
