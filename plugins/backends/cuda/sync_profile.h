#pragma once
// Where the host waits for the device. Every synchronisation of the backend goes through
// SyncProfile::sync with a label naming the step that ends there; the profile keeps, per label,
// how often it ran, how long the host blocked in it (device work still queued) and how long the
// host spent since the previous synchronisation (launches, uploads, host-side bookkeeping).
// statistics() reports it, so a latency-bound plan shows which step to fix (docs/gpu.md) without
// a profiler on the GPU machine.
#include <chrono>
#include <cstdint>
#include <map>
#include <string>

#include <cuda_runtime.h>
#include <nlohmann/json.hpp>

#include "cuda_check.h"
#include "kernel_timer.h"

namespace reconplan::cuda {

class SyncProfile {
 public:
  void sync(cudaStream_t stream, const char* what) {
    const auto t0 = Clock::now();
    check_cuda(cudaStreamSynchronize(stream), what);
    const auto t1 = Clock::now();
    Entry& e = entries_[context_ + what];
    ++e.count;
    e.wait_ns += ns(t1 - t0);
    if (last_ != Clock::time_point{}) e.host_ns += ns(t0 - last_);
    last_ = t1;
    timer_.collect();
  }
  /// Times the device work launched on `stream` in its scope as "call: what" (when enabled).
  KernelTimer::Phase phase(cudaStream_t stream, const char* what) {
    // (The label is built only when timing is on: phases sit on the per-call hot path.)
    return {timer_, stream, timer_.enabled() ? context_ + what : std::string()};
  }
  void enable_kernel_timing(bool on) { timer_.enable(on); }
  nlohmann::json kernel_times() const { return timer_.to_json(); }
  /// A backend call begins: its steps are reported as "call: step", and the caller's host time
  /// since the previous call is not charged to its first step.
  void call_started(const char* call) {
    context_ = std::string(call) + ": ";
    last_ = Clock::now();
  }

  nlohmann::json to_json() const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [label, e] : entries_) {
      j[label] = {{"count", e.count}, {"wait_s", e.wait_ns * 1e-9}, {"host_s", e.host_ns * 1e-9}};
    }
    return j;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static std::uint64_t ns(Clock::duration d) {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
  }
  struct Entry {
    std::uint64_t count = 0, wait_ns = 0, host_ns = 0;
  };
  std::map<std::string, Entry> entries_;
  Clock::time_point last_{};
  std::string context_;
  KernelTimer timer_;
};

}  // namespace reconplan::cuda
