#pragma once
// GPU time per labelled phase of the backend's calls, from CUDA events around the phase's
// launches (off by default: `time_kernels: true` in the backend section). The sync profile
// (sync_profile.h) says where the host waits; this says which device work fills that time, so a
// plan can be taken apart on a GPU machine that has no profiler.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <cuda_runtime.h>
#include <nlohmann/json.hpp>

#include "cuda_check.h"

namespace reconplan::cuda {

class KernelTimer {
 public:
  KernelTimer() = default;
  KernelTimer(const KernelTimer&) = delete;
  KernelTimer& operator=(const KernelTimer&) = delete;
  ~KernelTimer() {
    for (cudaEvent_t e : pool_) cudaEventDestroy(e);
    for (const Pending& p : pending_) cudaEventDestroy(p.start), cudaEventDestroy(p.stop);
  }

  struct Pending {
    std::string label;
    cudaEvent_t start = nullptr, stop = nullptr;
  };

  void enable(bool on) { enabled_ = on; }
  bool enabled() const { return enabled_; }

  /// Times the launches made on `stream` during its lifetime under `label`.
  class Phase {
   public:
    Phase(KernelTimer& timer, cudaStream_t stream, std::string label) : timer_(timer), stream_(stream) {
      if (!timer_.enabled_) return;
      pending_.label = std::move(label);
      pending_.start = timer_.event();
      check_cuda(cudaEventRecord(pending_.start, stream_), "recording a timing event");
    }
    ~Phase() {
      if (!timer_.enabled_ || !pending_.start) return;
      pending_.stop = timer_.event();
      if (cudaEventRecord(pending_.stop, stream_) == cudaSuccess) timer_.pending_.push_back(std::move(pending_));
    }
    Phase(const Phase&) = delete;
    Phase& operator=(const Phase&) = delete;

   private:
    KernelTimer& timer_;
    cudaStream_t stream_;
    Pending pending_;
  };

  /// Adds up the phases whose events completed (call after a synchronisation).
  void collect() {
    std::size_t kept = 0;
    for (Pending& p : pending_) {
      if (cudaEventQuery(p.stop) != cudaSuccess) {
        pending_[kept++] = std::move(p);
        continue;
      }
      float ms = 0.0f;
      check_cuda(cudaEventElapsedTime(&ms, p.start, p.stop), "reading a timing event");
      Entry& e = entries_[p.label];
      ++e.count;
      e.ms += ms;
      pool_.push_back(p.start);
      pool_.push_back(p.stop);
    }
    pending_.resize(kept);
  }

  nlohmann::json to_json() const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [label, e] : entries_) j[label] = {{"count", e.count}, {"gpu_s", e.ms * 1e-3}};
    return j;
  }

 private:
  struct Entry {
    std::uint64_t count = 0;
    double ms = 0.0;
  };
  cudaEvent_t event() {
    if (!pool_.empty()) {
      cudaEvent_t e = pool_.back();
      pool_.pop_back();
      return e;
    }
    cudaEvent_t e = nullptr;
    check_cuda(cudaEventCreate(&e), "creating a timing event");
    return e;
  }

  bool enabled_ = false;
  std::vector<Pending> pending_;
  std::vector<cudaEvent_t> pool_;
  std::map<std::string, Entry> entries_;
};

}  // namespace reconplan::cuda
