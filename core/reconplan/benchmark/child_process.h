#pragma once
// Child processes for the sweep and the performance benchmark: each is the reconplan executable
// itself (/proc/self/exe) with other arguments, its output going to a log file; waiting for one
// gives its exit code, wall time and peak memory (the kernel's resource usage of the child).
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace reconplan {

struct ChildProcess {
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
};

struct ChildOutcome {
  pid_t pid = -1;
  int exit_code = 0;        ///< 128 + signal for a killed child
  double wall_s = 0.0;
  double peak_memory_mb = 0.0;  ///< maximum resident set size
};

/// The running executable (/proc/self/exe), for starting reconplan again.
std::filesystem::path current_executable();

/// Starts `executable args...` with stdout and stderr into `log`. Throws InputError if the log
/// cannot be created or the process not started (an exec failure shows as exit code 127).
ChildProcess start_child(const std::filesystem::path& executable, const std::vector<std::string>& args,
                         const std::filesystem::path& log);
/// Waits for the given child.
ChildOutcome wait_child(const ChildProcess& child);
/// Waits for any of `children` and removes it from the list.
ChildOutcome wait_any_child(std::vector<ChildProcess>& children);

}  // namespace reconplan
