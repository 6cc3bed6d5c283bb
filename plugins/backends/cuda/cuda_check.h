#pragma once
// Turning CUDA runtime errors into DeviceError messages that name the cause and the fix. Host
// code only (compiled by the C++ compiler or nvcc), used wherever the backend calls the runtime.
#include <cstddef>
#include <string>

#include <cuda_runtime.h>

namespace reconplan::cuda {

/// The message for a failed runtime call: what was being done, the CUDA error, and what to do.
std::string describe_cuda_error(cudaError_t error, const std::string& what);

/// Throws DeviceError(describe_cuda_error(error, what)) unless error is cudaSuccess. An error
/// from an earlier asynchronous launch surfaces here too, so `what` names the call that saw it.
void check_cuda(cudaError_t error, const char* what);

/// After a kernel launch: checks the launch itself (bad configuration, no kernel image).
void check_launch(const char* kernel);

/// cudaMalloc that reports exhausted device memory with the size, the free memory and the fix.
void* device_allocate(std::size_t bytes, const char* what);

}  // namespace reconplan::cuda
