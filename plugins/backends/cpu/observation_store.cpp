#include "observation_store.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <atomic>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "reconplan/util/error.h"

namespace reconplan::cpu {

void ObservationStore::build(std::uint32_t num_samples, const std::vector<std::vector<std::uint32_t>>& samples_of_view,
                             const RaysOfView& rays_of_view) {
  count_.assign(num_samples, 0);
  for (const auto& samples : samples_of_view) {
    for (std::uint32_t s : samples) ++count_[s];
  }
  offset_.assign(num_samples, 0);
  capacity_.assign(num_samples, 0);
  std::size_t total = 0;
  num_rays_ = 0;
  for (std::uint32_t s = 0; s < num_samples; ++s) {
    offset_[s] = static_cast<std::uint32_t>(total);
    capacity_[s] = capacity_for(count_[s]);
    total += capacity_[s];
    num_rays_ += count_[s];
  }
  if (total > 0xFFFFFFF0u) {
    throw Error("cpu backend: more than 4 billion observation rays; use fewer samples (sampling.density_per_m2) "
                "or fewer views");
  }
  std::vector<ObservationRay>().swap(rays_);
  // Room for the lists the optimizer relocates, reserved up front: growing a vector of gigabytes
  // later would copy it (both copies resident at once). Reserved pages nothing has written to
  // take no memory.
  rays_.reserve(total + total / 16 + 64);
  rays_.resize(total);
  used_ = capacity_sum_ = total;
  std::fill(count_.begin(), count_.end(), 0u);
  constexpr std::size_t kViewsPerBlock = 256;
  std::vector<std::vector<ObservationRay>> block(kViewsPerBlock);
  for (std::size_t first = 0; first < samples_of_view.size(); first += kViewsPerBlock) {
    const std::size_t last = std::min(samples_of_view.size(), first + kViewsPerBlock);
    tbb::parallel_for(first, last, [&](std::size_t v) { block[v - first] = rays_of_view(v); });
    // Filled in view order, one thread: the order within a list never depends on threads.
    for (std::size_t v = first; v < last; ++v) {
      const auto& samples = samples_of_view[v];
      const auto& rays = block[v - first];
      if (rays.size() != samples.size()) throw Error("cpu backend: a view's rays and samples disagree (a backend bug)");
      for (std::size_t k = 0; k < samples.size(); ++k) {
        const std::uint32_t s = samples[k];
        rays_[offset_[s] + count_[s]++] = rays[k];
      }
    }
  }
}

void ObservationStore::release() {
  std::vector<ObservationRay>().swap(rays_);
  std::vector<std::uint32_t>().swap(offset_);
  std::vector<std::uint32_t>().swap(count_);
  std::vector<std::uint32_t>().swap(capacity_);
  num_rays_ = used_ = capacity_sum_ = 0;
}

void ObservationStore::reserve_rays(std::size_t size) {
  if (size > rays_.capacity()) rays_.reserve(size + size / 32 + 16);
  if (size > rays_.size()) rays_.resize(size);
}

void ObservationStore::add(std::span<const std::uint32_t> samples, std::span<const ObservationRay> rays) {
  std::vector<std::uint32_t> overflow;  // positions k whose list is full
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::uint32_t s = samples[k];
    if (count_[s] < capacity_[s]) {
      rays_[offset_[s] + count_[s]++] = rays[k];
    } else {
      overflow.push_back(static_cast<std::uint32_t>(k));
    }
  }
  if (!overflow.empty()) {
    std::size_t growth = 0;
    for (std::uint32_t k : overflow) growth += capacity_for(count_[samples[k]] + 1);
    // Out of room: squeeze the holes out first (one copy of the array instead of a reallocation
    // now and a compaction soon after).
    if (used_ + growth > rays_.capacity() && used_ > capacity_sum_) compact(growth);
    if (used_ + growth > 0xFFFFFFF0u) throw Error("cpu backend: observation array exceeds 4 billion rays");
    reserve_rays(used_ + growth);
    for (std::uint32_t k : overflow) {
      const std::uint32_t s = samples[k];
      const std::uint32_t cap = capacity_for(count_[s] + 1);
      capacity_sum_ += cap - capacity_[s];
      std::copy(rays_.begin() + offset_[s], rays_.begin() + offset_[s] + count_[s], rays_.begin() + used_);
      offset_[s] = static_cast<std::uint32_t>(used_);
      capacity_[s] = cap;
      used_ += cap;
      rays_[offset_[s] + count_[s]++] = rays[k];
      ++relocations_;
    }
  }
  num_rays_ += samples.size();
  // Holes left by relocated lists: compact when they exceed 1/32 of the rays.
  if (used_ - capacity_sum_ > num_rays_ / 32 + 64) compact(0);
}

void ObservationStore::remove(std::span<const std::uint32_t> samples, std::uint32_t view) {
  std::atomic<bool> missing{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples.size(), 2048), [&](const auto& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      const std::uint32_t s = samples[k];
      ObservationRay* list = rays_.data() + offset_[s];
      std::uint32_t n = count_[s], i = 0;
      while (i < n && list[i].view != view) ++i;
      if (i == n) {
        missing.store(true, std::memory_order_relaxed);
        continue;
      }
      // Keep the remaining order (so h sums in a reproducible order): shift the tail down.
      for (; i + 1 < n; ++i) list[i] = list[i + 1];
      count_[s] = n - 1;
    }
  });
  if (missing) throw Error("cpu backend: view " + std::to_string(view) + " misses from an observation list (a bug)");
  num_rays_ -= samples.size();
}

std::vector<ObservationRay> ObservationStore::rays_of(std::span<const std::uint32_t> samples,
                                                     std::uint32_t view) const {
  std::vector<ObservationRay> out(samples.size());
  std::atomic<bool> missing{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples.size(), 2048), [&](const auto& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      const std::span<const ObservationRay> rays = list(samples[k]);
      const auto it = std::find_if(rays.begin(), rays.end(), [&](const ObservationRay& ray) { return ray.view == view; });
      if (it == rays.end()) {
        missing.store(true, std::memory_order_relaxed);
      } else {
        out[k] = *it;
      }
    }
  });
  if (missing) throw Error("cpu backend: view " + std::to_string(view) + " misses from an observation list (a bug)");
  return out;
}

void ObservationStore::compact(std::size_t growth) {
  // Squeeze out the holes and give every list its one spare slot again, in place: a city's array
  // (gigabytes) is never held twice. Lists are taken in the order they lie in the array. First
  // each moves down to a tight layout (no slack): its new start is at or below its old one, since
  // the lists before it occupied at least their counts below it. Then, from the last, each moves
  // up to its final place with its spare slot: at or above its tight place, and above every list
  // not yet moved. The order within each list is kept, so results do not depend on compactions.
  const std::size_t n = count_.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  tbb::parallel_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return offset_[a] != offset_[b] ? offset_[a] < offset_[b] : a < b;
  });
  ObservationRay* data = rays_.data();
  std::size_t tight = 0, total = 0;
  for (std::uint32_t s : order) {
    if (count_[s] > 0) std::memmove(data + tight, data + offset_[s], count_[s] * sizeof(ObservationRay));
    offset_[s] = static_cast<std::uint32_t>(tight);
    tight += count_[s];
    total += capacity_for(count_[s]);
  }
  if (total > rays_.size()) {  // only if nearly every list was full: the array grows once
    reserve_rays(total + growth);
    data = rays_.data();
  }
  std::size_t end = total;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const std::uint32_t s = *it;
    const std::uint32_t cap = capacity_for(count_[s]);
    end -= cap;
    if (count_[s] > 0) std::memmove(data + end, data + offset_[s], count_[s] * sizeof(ObservationRay));
    offset_[s] = static_cast<std::uint32_t>(end);
    capacity_[s] = cap;
  }
  used_ = capacity_sum_ = total;
  ++compactions_;
}

}  // namespace reconplan::cpu
