#pragma once
// The process's resident memory, for the per-stage figures of a plan (summary.json) and the
// city-size benchmarks: what a stage peaked at, not only the run's overall maximum.
#include <cstddef>

namespace reconplan {

struct MemoryUsage {
  std::size_t resident_bytes = 0;       ///< now (VmRSS)
  std::size_t peak_resident_bytes = 0;  ///< high-water mark since the last reset_peak_memory() (VmHWM)
};

/// From /proc/self/status; zeros where it cannot be read (not Linux).
MemoryUsage memory_usage();
/// Restarts the high-water mark at the current resident size (Linux ≥ 4.0: /proc/self/clear_refs
/// "5"); false where the kernel does not allow it (the mark then covers the whole run so far).
bool reset_peak_memory();

}  // namespace reconplan
