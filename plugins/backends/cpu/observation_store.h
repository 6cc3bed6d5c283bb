#pragma once
// Per-sample observation lists (paper §4.3) in one array with a little slack per list, so that a
// view's rays can be added and removed in place. A list that outgrows its slack moves to the end
// of the array; the array is compacted when the holes this leaves grow beyond a fraction of the
// rays. The order within a list depends only on the order of operations, never on threads.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "reconplan/engine/observation.h"

namespace reconplan::cpu {

class ObservationStore {
 public:
  /// View v's rays for the samples samples_of_view[v], in that order.
  using RaysOfView = std::function<std::vector<ObservationRay>(std::size_t view)>;
  /// Builds all lists at once; lists get the rays in view order. The rays are made by
  /// `rays_of_view` a block of views at a time (in parallel) and dropped once stored: holding every
  /// view's rays besides the lists would double the largest allocation of a city-size plan.
  void build(std::uint32_t num_samples, const std::vector<std::vector<std::uint32_t>>& samples_of_view,
             const RaysOfView& rays_of_view);

  /// Frees every list (before a rebuild, so that old and new lists never coexist).
  void release();
  /// Adds ray[k] to the list of samples[k] (distinct samples).
  void add(std::span<const std::uint32_t> samples, std::span<const ObservationRay> rays);
  /// Removes the ray of `view` from each listed sample's list. Throws Error if one is missing
  /// (the lists and the view's sample set disagree: a backend bug).
  void remove(std::span<const std::uint32_t> samples, std::uint32_t view);

  /// The ray of `view` in each listed sample's list (Error if one is missing, as remove()).
  std::vector<ObservationRay> rays_of(std::span<const std::uint32_t> samples, std::uint32_t view) const;

  ObservationListsView view() const {
    return {rays_.data(), offset_.data(), count_.data(), static_cast<std::uint32_t>(count_.size())};
  }
  std::uint32_t count(std::uint32_t sample) const { return count_[sample]; }
  std::span<const ObservationRay> list(std::uint32_t sample) const {
    return {rays_.data() + offset_[sample], count_[sample]};
  }
  const std::vector<std::uint32_t>& counts() const { return count_; }
  std::size_t num_rays() const { return num_rays_; }
  /// Bytes of the ray array in use, the lists' spare slots and holes included (room reserved for
  /// growth that nothing has written to is not resident and not counted).
  std::size_t ray_bytes() const { return rays_.size() * sizeof(ObservationRay); }
  /// Bytes of the per-sample index arrays (offset, count, capacity).
  std::size_t index_bytes() const { return 3 * count_.capacity() * sizeof(std::uint32_t); }
  std::uint64_t relocations() const { return relocations_; }
  std::uint64_t compactions() const { return compactions_; }

 private:
  // One spare slot per list after a build or compaction: moving a view frees a slot in each
  // sample it saw and mostly refills the same samples, so a move rarely relocates a list. A list
  // that does outgrow its slot moves to the end of the array with one spare slot again.
  static std::uint32_t capacity_for(std::uint32_t count) { return count ? count + 1 : 0; }
  /// Removes the holes; reserves room for `growth` more slots.
  void compact(std::size_t growth);
  void reserve_rays(std::size_t size);
  std::vector<ObservationRay> rays_;
  std::vector<std::uint32_t> offset_, count_, capacity_;
  std::size_t num_rays_ = 0;
  std::size_t used_ = 0;   ///< end of the last list in rays_
  std::size_t capacity_sum_ = 0;  ///< Σ list capacities (used_ − capacity_sum_: holes)
  std::uint64_t relocations_ = 0, compactions_ = 0;
};

}  // namespace reconplan::cpu
