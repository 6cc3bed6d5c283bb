#pragma once
// Finding and opening the CUDA device, with one clear DeviceError (cause and fix) for each way it
// can fail: no device, a driver too old for the runtime, a device index out of range, a device
// older than the code in this build.
#include <cstddef>
#include <string>

namespace reconplan::cuda {

struct DeviceInfo {
  int index = 0;
  std::string name;
  int compute_major = 0, compute_minor = 0;
  std::size_t total_bytes = 0;
  int multiprocessors = 0;
  int driver_version = 0;   ///< CUDA version the driver supports, e.g. 13000
  int runtime_version = 0;  ///< CUDA runtime this backend was built with
};

/// Selects device `index` for this thread, checks that it can run this build's kernels, and
/// returns its description. Throws DeviceError naming the cause and the fix.
DeviceInfo open_device(int index);

/// Empty if device `index` is usable, else the reason (the DeviceError message). Never throws.
std::string device_unusable_reason(int index);

/// "NVIDIA H100 80GB HBM3 (compute 9.0, 132 SMs, 79.6 GiB, driver CUDA 13.0)".
std::string describe(const DeviceInfo& info);

}  // namespace reconplan::cuda
