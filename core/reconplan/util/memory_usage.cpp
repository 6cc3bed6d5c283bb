#include "reconplan/util/memory_usage.h"

#include <fstream>
#include <sstream>
#include <string>

namespace reconplan {

MemoryUsage memory_usage() {
  MemoryUsage usage;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    std::istringstream fields(line);
    std::string key;
    std::size_t kib = 0;
    if (!(fields >> key >> kib)) continue;
    if (key == "VmRSS:") usage.resident_bytes = kib * 1024;
    if (key == "VmHWM:") usage.peak_resident_bytes = kib * 1024;
  }
  return usage;
}

bool reset_peak_memory() {
  std::ofstream clear("/proc/self/clear_refs");
  if (!clear) return false;
  clear << "5";
  clear.flush();
  return static_cast<bool>(clear);
}

}  // namespace reconplan
