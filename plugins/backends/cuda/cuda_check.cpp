#include "cuda_check.h"

#include <sstream>

#include "reconplan/util/error.h"

namespace reconplan::cuda {
namespace {

std::string version_string(int v) { return std::to_string(v / 1000) + "." + std::to_string((v % 1000) / 10); }

}  // namespace

std::string describe_cuda_error(cudaError_t error, const std::string& what) {
  std::ostringstream s;
  s << "cuda backend: " << what << ": ";
  switch (error) {
    case cudaErrorNoDevice:
      s << "no CUDA device found (" << cudaGetErrorName(error)
        << "); run on a machine with an NVIDIA GPU and its driver, check that the device is visible "
           "(nvidia-smi, CUDA_VISIBLE_DEVICES), or set `backend: cpu` (or `backend: auto`)";
      break;
    case cudaErrorInsufficientDriver: {
      int driver = 0;
      cudaDriverGetVersion(&driver);
      s << "the NVIDIA driver is too old for this build (driver supports CUDA "
        << (driver > 0 ? version_string(driver) : std::string("none")) << ", the backend was built with CUDA "
        << version_string(CUDART_VERSION) << "); update the NVIDIA driver or set `backend: cpu`";
      break;
    }
    case cudaErrorMemoryAllocation: {
      std::size_t free_bytes = 0, total_bytes = 0;
      cudaMemGetInfo(&free_bytes, &total_bytes);
      s << "device memory exhausted (" << (free_bytes >> 20) << " MiB free of " << (total_bytes >> 20)
        << " MiB); lower `sampling.density_per_m2` or `backend.max_queries_per_launch`, free the GPU of other "
           "programs, or use a GPU with more memory";
      break;
    }
    case cudaErrorNoKernelImageForDevice:
    case cudaErrorUnsupportedPtxVersion:
    case cudaErrorInvalidDeviceFunction: {
      int device = 0, major = 0, minor = 0;
      cudaGetDevice(&device);
      cudaDeviceGetAttribute(&major, cudaDevAttrComputeCapabilityMajor, device);
      cudaDeviceGetAttribute(&minor, cudaDevAttrComputeCapabilityMinor, device);
      s << "this build has no code the device can run (" << cudaGetErrorName(error) << ", device compute capability "
        << major << "." << minor << "); rebuild with -DCMAKE_CUDA_ARCHITECTURES=" << major << minor
        << " or update the NVIDIA driver";
      break;
    }
    default:
      s << cudaGetErrorName(error) << ": " << cudaGetErrorString(error);
      break;
  }
  return s.str();
}

void check_cuda(cudaError_t error, const char* what) {
  if (error == cudaSuccess) return;
  cudaGetLastError();  // clear a non-sticky error so later calls do not report it again
  throw DeviceError(describe_cuda_error(error, what));
}

void check_launch(const char* kernel) { check_cuda(cudaGetLastError(), kernel); }

void* device_allocate(std::size_t bytes, const char* what) {
  if (bytes == 0) return nullptr;
  void* p = nullptr;
  const cudaError_t error = cudaMalloc(&p, bytes);
  if (error != cudaSuccess) {
    cudaGetLastError();
    std::ostringstream s;
    s << "allocating " << ((bytes + (1u << 20) - 1) >> 20) << " MiB for " << what;
    throw DeviceError(describe_cuda_error(error, s.str()));
  }
  return p;
}

}  // namespace reconplan::cuda
