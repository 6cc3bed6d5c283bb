#include "reconplan/pipeline/stage_timer.h"

#include <condition_variable>
#include <mutex>
#include <new>
#include <string>
#include <thread>

#include <spdlog/spdlog.h>

#include "reconplan/util/error.h"
#include "reconplan/util/memory_usage.h"
#include "reconplan/util/termination.h"

namespace reconplan {
namespace {

/// While a stage runs, a line every `interval` saying it is still running, for how long and with
/// how much memory: the steps without a progress counter of their own (rasterising a city's
/// proxy, building its BVH) take minutes on city-size inputs.
class StageHeartbeat {
 public:
  StageHeartbeat(std::string stage, std::chrono::seconds interval)
      : stage_(std::move(stage)), interval_(interval), thread_([this] { beat(); }) {}
  ~StageHeartbeat() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

 private:
  void beat() {
    const auto start = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, interval_, [this] { return done_; })) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      spdlog::info("stage {}: running for {:.0f} s, memory {:.2f} GiB", stage_, seconds,
                   static_cast<double>(memory_usage().resident_bytes) / (1024.0 * 1024.0 * 1024.0));
    }
  }
  std::string stage_;
  std::chrono::seconds interval_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;  // last: starts after the members it uses
};

}  // namespace

void StageTimer::run(const std::string& name, const std::function<nlohmann::json()>& body) {
  // The safe point of an interruption: between stages, with every earlier stage's files complete.
  Termination::throw_if_cancelled("before the " + name + " stage");
  spdlog::info("stage {}: started", name);
  const bool per_stage_peak = reset_peak_memory();
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json result;
  try {
    const StageHeartbeat heartbeat(name, std::chrono::seconds(30));
    result = body();
  } catch (const std::bad_alloc&) {
    // Never a bare std::bad_alloc: say where, and what makes the plan smaller.
    throw InputError("stage " + name + " ran out of memory; the input is too large for this machine at these "
                     "settings: set an area of interest (proxy.area_of_interest, proxy.target_buffer_m), restrict "
                     "proxy.targets, or lower sampling.density_per_m2");
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary_["stages"][name] = seconds;
  if (!result.is_null()) summary_["results"][name] = std::move(result);
  // The peak of this stage where the kernel lets the mark be reset, else of the run so far.
  const MemoryUsage memory = memory_usage();
  constexpr double kMiB = 1024.0 * 1024.0;
  summary_["stage_memory_mb"][name] = {{"peak", static_cast<double>(memory.peak_resident_bytes) / kMiB},
                                       {"end", static_cast<double>(memory.resident_bytes) / kMiB},
                                       {"peak_is_per_stage", per_stage_peak}};
  spdlog::info("stage {}: done in {:.2f} s, peak memory {:.2f} GiB", name, seconds,
               static_cast<double>(memory.peak_resident_bytes) / (kMiB * 1024.0));
}

void StageTimer::skip(const std::string& name, const std::string& reason) {
  spdlog::info("stage {}: skipped ({})", name, reason);
  summary_["skipped"][name] = reason;
}

double StageTimer::total_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace reconplan
