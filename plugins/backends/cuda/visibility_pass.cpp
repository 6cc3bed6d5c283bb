#include "visibility_pass.h"

#include <algorithm>

#include "reconplan/util/error.h"

namespace reconplan::cuda {

VisibilityPass::VisibilityPass(const DeviceScene& scene, std::uint32_t max_queries, SyncProfile& profile)
    : scene_(scene), profile_(profile) {
  const std::uint32_t capacity = std::max<std::uint32_t>(max_queries, 64 * 1024);
  queries_.allocate(capacity, "visible-sample queries");
  query_candidate_.allocate(capacity, "visible-sample queries");
  counters_.allocate(3, "counters");
  rays_counter_.allocate(1, "counters");
  check_cuda(cudaMemset(rays_counter_.data(), 0, sizeof(unsigned long long)), "cudaMemset");
}

void VisibilityPass::run(const DeviceCandidate* candidates, std::uint32_t num_candidates, const VisibilityRules& rules,
                         cudaStream_t stream, const std::function<void(const VisibleGroup&)>& fn,
                         bool with_removal) {
  if (num_candidates == 0) return;
  const DeviceSampleView samples = scene_.samples();
  // 1. Count the work items of every candidate.
  per_candidate_.reserve_discard(num_candidates, "per-candidate counters");
  per_candidate_.fill_zero(stream, "clearing per-candidate counters");
  {
    auto phase = profile_.phase(stream, "culling clusters (count)");
    launch_cull_clusters(candidates, 0, num_candidates, samples, rules, nullptr, 0, nullptr, per_candidate_.data(),
                         stream);
  }
  host_counts_.resize(num_candidates);
  check_cuda(cudaMemcpyAsync(host_counts_.data(), per_candidate_.data(), num_candidates * sizeof(std::uint32_t),
                             cudaMemcpyDeviceToHost, stream),
             "reading work-item counts");
  profile_.sync(stream, "culling candidate clusters");

  // 2. Groups of consecutive candidates whose samples surely fit the query buffer.
  std::uint32_t first = 0;
  while (first < num_candidates) {
    std::uint64_t items = 0;
    std::uint32_t end = first;
    while (end < num_candidates &&
           (end == first || (items + host_counts_[end]) * 32ull <= queries_.capacity())) {
      items += host_counts_[end++];
    }
    const std::uint64_t slots = items * 32ull;
    if (slots > 0xffffffffull) throw DeviceError("cuda backend: one candidate sees more than 2^32 samples");
    if (slots > queries_.capacity()) {  // a single candidate larger than the buffer
      queries_.reserve_discard(slots, "visible-sample queries");
      query_candidate_.reserve_discard(slots, "visible-sample queries");
    }
    if (items > 0) {
      // 3. Cull (emit) and trace the group.
      VisibleQueries out;
      {
        auto phase = profile_.phase(stream, "culling clusters and tracing visibility rays");
        items_.reserve_discard(items, "candidate work items");
        check_cuda(cudaMemsetAsync(counters_.data(), 0, 3 * sizeof(std::uint32_t), stream), "cudaMemsetAsync");
        launch_cull_clusters(candidates, first, end - first, samples, rules, items_.data(),
                             static_cast<std::uint32_t>(items_.capacity()), counters_.data(), nullptr, stream);
        out.queries = queries_.data();
        out.candidate = query_candidate_.data();
        out.capacity = static_cast<std::uint32_t>(queries_.capacity());
        out.counter = counters_.data() + 1;
        out.rays_traced = rays_counter_.data();
        if (with_removal) {  // as large as the query buffer: at most one removal ray per query
          removal_.reserve_discard(queries_.capacity(), "moving views' rays");
          removal_index_.reserve_discard(queries_.capacity(), "moving views' rays");
          out.removal = removal_.data();
          out.removal_index = removal_index_.data();
          out.removal_counter = counters_.data() + 2;
        }
        launch_trace_items(items_.data(), static_cast<std::uint32_t>(items), candidates, samples, scene_.bvh(),
                           rules, out, stream);
      }
      std::uint32_t found[2] = {0, 0};  // visible samples, moving views' rays
      check_cuda(cudaMemcpyAsync(found, counters_.data() + 1, sizeof found, cudaMemcpyDeviceToHost, stream),
                 "reading the visible-sample count");
      check_cuda(cudaMemcpyAsync(&rays_traced_, rays_counter_.data(), sizeof rays_traced_, cudaMemcpyDeviceToHost,
                                 stream),
                 "reading the ray count");
      profile_.sync(stream, "tracing visibility rays");
      VisibleGroup group{queries_.data(), query_candidate_.data(), found[0], first, end - first};
      if (with_removal) {
        group.removal = removal_.data();
        group.removal_index = removal_index_.data();
        group.num_removal = found[1];
      }
      fn(group);
    } else {
      fn(VisibleGroup{queries_.data(), query_candidate_.data(), 0, first, end - first});
    }
    first = end;
  }
}

}  // namespace reconplan::cuda
