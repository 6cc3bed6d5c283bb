#pragma once
// The `cuda` backend: the reconstructability engine on an NVIDIA GPU, with the same semantics as
// the `cpu` backend (visibility rules, orientation search, ΔO) so that a config switches between
// them with `backend: cuda` alone.
//
// The host only schedules. On the device live: the proxy's SAH BVH (built on the CPU), the
// samples in Morton order with clusters of 32, the observation lists (ObservationListsView layout
// with slack, rays added and removed in place), h(s), the objective, and the orientation search.
// A batch of candidates runs as: cull (candidate, cluster) pairs → one warp per pair traces the
// visibility rays → the heuristic's device_ray_gains → gains grouped per candidate → one block per
// candidate searches the orientation (histogram, convolution, refinement) and sums ΔO exactly.
// Sums are 64-bit fixed point, so results do not depend on thread timing.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "reconplan/config/parameters.h"
#include "reconplan/engine/backend_base.h"

namespace reconplan::cuda {

struct DeviceState;  // everything on the device (cuda_backend.cpp)

/// Built only where nvcc was found; elsewhere the plugin loads and creating it explains how to get
/// CUDA (cuda_backend.cpp).
class CudaBackend final : public BackendBase {
 public:
  static ParameterSchema schema();
  explicit CudaBackend(const ParameterSet& params);
  ~CudaBackend() override;

  BackendSpecs specs() const override { return {"cuda", true, true}; }
  std::string description() const override;

  double objective() const override;
  EngineFigures figures() const override;
  ProgressFigures progress() const override;
  std::vector<float> sample_values() const override;
  std::vector<std::uint32_t> observation_counts() const override;
  std::vector<std::uint32_t> visible_samples(const ViewPose& pose) override;
  void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
  nlohmann::json statistics() const override;
  nlohmann::json microbenchmark(const nlohmann::json& request) override;

 private:
  void prepare_scene(const EngineScene& scene) override;
  void rebuild_views(std::size_t previous_views) override;
  void activate_rays(std::span<const std::uint32_t> ids) override;
  void deactivate_rays(std::span<const std::uint32_t> ids) override;
  void move_rays(std::span<const std::uint32_t> ids) override;
  void evaluate(std::span<const CandidateQuery> queries, std::span<CandidateResult> results) override;
  double view_removal_delta(std::uint32_t id) override;

  /// Traces the views' frusta and adds their rays to the lists (views become active).
  void add_rays(std::span<const std::uint32_t> ids);
  /// Removes the views' rays from the lists, updating h incrementally (no refresh; views become
  /// inactive).
  void remove_rays(std::span<const std::uint32_t> ids);
  /// After lists changed: sorts touched lists, recomputes h where more than one ray changed (one
  /// changed ray updates h incrementally by its pair terms), then the objective and |U|.
  void refresh();

  int device_index_;
  double ray_epsilon_m_;
  std::int64_t max_queries_;
  bool time_kernels_;
  std::unique_ptr<DeviceState> device_;
};

}  // namespace reconplan::cuda
