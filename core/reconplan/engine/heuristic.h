#pragma once
// The heuristic plugin kind: the pairwise view contribution c(s, V1, V2) of the paper (Eq. 2) and
// the per-sample reconstructability h(s) = Σ_{i<j} c(s, Vi, Vj) (Eq. 6).
//
// A heuristic's math lives in a header of RECONPLAN_HD functions. Its CPU entry points loop over
// batches; its device entry points (compiled into the same plugin when nvcc is present) launch
// the plugin's own kernels on device buffers that the backend hands over. Device code is never
// linked across libraries, so backends only call these entry points: adding a heuristic never
// requires editing a backend.
#include <cstdint>
#include <span>
#include <string>

#include "reconplan/camera/camera.h"
#include "reconplan/engine/observation.h"

namespace reconplan {

/// What a heuristic is like, for backends that adapt to it (one struct, so that a new capability
/// is a field, not a virtual; as BackendSpecs).
struct HeuristicSpecs {
  /// Built with nvcc: the device entry points of Heuristic work (the cuda backend needs them).
  bool has_device_code = false;
};

class Heuristic {
 public:
  virtual ~Heuristic() = default;

  /// Called once before use; resolves parameters that depend on the camera (e.g. d_max from a
  /// target ground sample distance).
  virtual void setup(const Camera& camera) = 0;

  /// The reach d_max of a view: beyond it a view contributes nothing, so visibility tests stop
  /// there and views farther apart than 2·d_max are independent.
  virtual double max_distance_m() const = 0;

  /// c(s, a, b) for two rays of the same sample (local frame).
  virtual float pair_contribution(const ObservationRay& a, const ObservationRay& b) const = 0;

  /// h for the listed samples (all samples, in order, if `samples` is empty), written to h_out
  /// (same length as samples, or num_samples).
  virtual void sample_values(const ObservationListsView& lists, std::span<const std::uint32_t> samples,
                             std::span<float> h_out) const = 0;

  /// gain_out[k] = Σ_{r ∈ list(queries[k].sample), r.view ≠ queries[k].ray.view} c(queries[k].ray, r).
  virtual void ray_gains(const ObservationListsView& lists, std::span<const RayGainQuery> queries,
                         std::span<float> gain_out) const = 0;

  /// Its capabilities; the default is a CPU-only heuristic.
  virtual HeuristicSpecs specs() const { return {}; }
  /// Device versions of sample_values / ray_gains. All pointers are device pointers (the lists'
  /// arrays too); `stream` is a cudaStream_t. `samples` may be null for all samples. Throws
  /// DeviceError if the plugin has no device code (specs().has_device_code is false).
  virtual void device_sample_values(const ObservationListsView& lists, const std::uint32_t* samples,
                                    std::uint32_t num_samples, float* h_out, void* stream) const;
  virtual void device_ray_gains(const ObservationListsView& lists, const RayGainQuery* queries,
                                std::uint32_t num_queries, float* gain_out, void* stream) const;
};

}  // namespace reconplan
