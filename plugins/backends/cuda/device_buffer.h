#pragma once
// An owning, typed device allocation (RAII) with host transfers, and the backend-wide tally of
// device memory (current and peak) that the statistics report.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include <cuda_runtime.h>

#include "cuda_check.h"

namespace reconplan::cuda {

/// Device bytes held by all DeviceBuffers of this process, and the most ever held at once.
struct DeviceMemoryTally {
  static std::atomic<std::size_t>& current() {
    static std::atomic<std::size_t> bytes{0};
    return bytes;
  }
  static std::atomic<std::size_t>& peak() {
    static std::atomic<std::size_t> bytes{0};
    return bytes;
  }
  static void add(std::size_t bytes) {
    const std::size_t now = current().fetch_add(bytes) + bytes;
    std::size_t seen = peak().load();
    while (now > seen && !peak().compare_exchange_weak(seen, now)) {
    }
  }
  static void remove(std::size_t bytes) { current().fetch_sub(bytes); }
};

template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  DeviceBuffer(std::size_t count, const char* what) { allocate(count, what); }
  ~DeviceBuffer() { release(); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept { swap(o); }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    if (this != &o) {
      release();
      swap(o);
    }
    return *this;
  }

  /// Discards the contents and holds exactly `count` elements.
  void allocate(std::size_t count, const char* what) {
    release();
    data_ = static_cast<T*>(device_allocate(count * sizeof(T), what));
    size_ = count;
    capacity_ = count;
    DeviceMemoryTally::add(capacity_ * sizeof(T));
  }
  /// Holds at least `count` elements (contents discarded if it must grow), growing by 1.5x so that
  /// scratch buffers of varying batch sizes settle quickly.
  void reserve_discard(std::size_t count, const char* what) {
    if (count <= capacity_) {
      size_ = count;
      return;
    }
    const std::size_t grown = std::max(count, capacity_ + capacity_ / 2);
    allocate(grown, what);
    size_ = count;
  }
  void release() {
    if (data_) {
      cudaFree(data_);
      DeviceMemoryTally::remove(capacity_ * sizeof(T));
    }
    data_ = nullptr;
    size_ = capacity_ = 0;
  }

  void upload(std::span<const T> host, const char* what) {
    if (host.size() != size_) allocate(host.size(), what);
    if (!host.empty()) check_cuda(cudaMemcpy(data_, host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice), what);
  }
  void upload_async(std::span<const T> host, cudaStream_t stream, const char* what) {
    if (host.size() > capacity_) reserve_discard(host.size(), what);
    size_ = host.size();
    if (!host.empty())
      check_cuda(cudaMemcpyAsync(data_, host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice, stream), what);
  }
  std::vector<T> download(const char* what) const {
    std::vector<T> host(size_);
    if (size_) check_cuda(cudaMemcpy(host.data(), data_, size_ * sizeof(T), cudaMemcpyDeviceToHost), what);
    return host;
  }
  void fill_zero(cudaStream_t stream, const char* what) {
    if (size_) check_cuda(cudaMemsetAsync(data_, 0, size_ * sizeof(T), stream), what);
  }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }

 private:
  void swap(DeviceBuffer& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(capacity_, o.capacity_);
  }
  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace reconplan::cuda
