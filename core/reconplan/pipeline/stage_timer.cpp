#include "reconplan/pipeline/stage_timer.h"

#include <new>

#include <spdlog/spdlog.h>

#include "reconplan/util/error.h"
#include "reconplan/util/memory_usage.h"
#include "reconplan/util/termination.h"

namespace reconplan {

void StageTimer::run(const std::string& name, const std::function<nlohmann::json()>& body) {
  // The safe point of an interruption: between stages, with every earlier stage's files complete.
  Termination::throw_if_cancelled("before the " + name + " stage");
  spdlog::info("stage {}: started", name);
  const bool per_stage_peak = reset_peak_memory();
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json result;
  try {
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
