#include "device_status.h"

#include <cstdio>

#include <cuda_runtime.h>

#include "cuda_check.h"
#include "engine_kernels.h"
#include "reconplan/util/error.h"

namespace reconplan::cuda {

DeviceInfo open_device(int index) {
  DeviceInfo info;
  info.index = index;
  check_cuda(cudaRuntimeGetVersion(&info.runtime_version), "querying the CUDA runtime");
  // cudaDriverGetVersion reports 0 when no driver is installed at all.
  check_cuda(cudaDriverGetVersion(&info.driver_version), "querying the NVIDIA driver");
  if (info.driver_version == 0) {
    throw DeviceError("cuda backend: no NVIDIA driver found (libcuda.so is not loadable); install the NVIDIA driver "
                      "or set `backend: cpu`");
  }
  int count = 0;
  check_cuda(cudaGetDeviceCount(&count), "looking for CUDA devices");
  if (count == 0) check_cuda(cudaErrorNoDevice, "looking for CUDA devices");
  if (index < 0 || index >= count) {
    throw DeviceError("cuda backend: device " + std::to_string(index) + " does not exist (" + std::to_string(count) +
                      " CUDA device(s) found); set `backend.device` to 0.." + std::to_string(count - 1));
  }
  check_cuda(cudaSetDevice(index), "selecting the CUDA device");
  cudaDeviceProp prop{};
  check_cuda(cudaGetDeviceProperties(&prop, index), "reading the device properties");
  info.name = prop.name;
  info.compute_major = prop.major;
  info.compute_minor = prop.minor;
  info.total_bytes = prop.totalGlobalMem;
  info.multiprocessors = prop.multiProcessorCount;
  if (prop.major * 10 + prop.minor < 75) {
    throw DeviceError("cuda backend: device " + info.name + " has compute capability " + std::to_string(prop.major) +
                      "." + std::to_string(prop.minor) + "; this build needs 7.5 or newer; use `backend: cpu`");
  }
  // A launch proves that the build holds code this device and driver can run (the PTX for
  // newer GPUs needs a driver at least as new as the toolkit).
  launch_device_probe();
  return info;
}

std::string device_unusable_reason(int index) {
  try {
    open_device(index);
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::string describe(const DeviceInfo& info) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s (compute %d.%d, %d SMs, %.1f GiB, driver CUDA %d.%d)", info.name.c_str(),
                info.compute_major, info.compute_minor, info.multiprocessors, info.total_bytes / 1073741824.0,
                info.driver_version / 1000, (info.driver_version % 1000) / 10);
  return buf;
}

}  // namespace reconplan::cuda
