// Heuristic plugin `smith2018`: the reconstructability heuristic of Smith et al. 2018 (Eq. 2-6).
//
// | parameter      | default | unit  | meaning                                                    |
// |----------------|---------|-------|------------------------------------------------------------|
// | k1             | 32      | 1/rad | steepness of the triangulation logistic w1 (Eq. 3)          |
// | alpha1_deg     | 11.25   | deg   | midpoint α1 of w1 (π/16)                                    |
// | k3             | 8       | 1/rad | steepness of the matchability logistic w3 (Eq. 5)           |
// | alpha3_deg     | 45      | deg   | midpoint α3 of w3 (π/4)                                     |
// | max_distance_m | 50      | m     | d_max of w2 (Eq. 4); 0 derives it from target_gsd_m         |
// | target_gsd_m   | 0       | m     | GSD whose distance is d_max (used when max_distance_m = 0)   |
#include <numbers>

#include "reconplan/engine/pair_heuristic.h"
#include "reconplan/plugin/plugin.h"
#include "smith2018_device.h"

namespace reconplan {

class Smith2018Heuristic final : public PairHeuristic<smith2018::Pair> {
 public:
  static ParameterSchema schema() {
    ParameterSchema s;
    s.real("k1", 32.0).min(0.0).with_unit("1/rad").describe("steepness of the triangulation logistic w1 (Eq. 3)");
    s.real("alpha1_deg", 180.0 / 16.0).range(0.0, 180.0).with_unit("deg").describe("midpoint of w1 (pi/16)");
    s.real("k3", 8.0).min(0.0).with_unit("1/rad").describe("steepness of the matchability logistic w3 (Eq. 5)");
    s.real("alpha3_deg", 45.0).range(0.0, 180.0).with_unit("deg").describe("midpoint of w3 (pi/4)");
    add_reach_parameters(s);
    return s;
  }

  explicit Smith2018Heuristic(const ParameterSet& params) : params_(params) {}

  void setup(const Camera& camera) override {
    const double d_max = resolve_max_distance(params_, camera);
    smith2018::Pair pair;
    pair.params.k1 = static_cast<float>(params_.get_real("k1"));
    pair.params.alpha1_rad = static_cast<float>(params_.get_real("alpha1_deg") * std::numbers::pi / 180.0);
    pair.params.k3 = static_cast<float>(params_.get_real("k3"));
    pair.params.alpha3_rad = static_cast<float>(params_.get_real("alpha3_deg") * std::numbers::pi / 180.0);
    pair.params.inv_max_distance = static_cast<float>(1.0 / d_max);
    set_pair(pair, d_max);
  }

#if defined(RECONPLAN_WITH_CUDA)
  bool has_device_code() const override { return true; }
  void device_sample_values(const ObservationListsView& lists, const std::uint32_t* samples,
                            std::uint32_t num_samples, float* h_out, void* stream) const override {
    smith2018::device_sample_values(pair_function(), lists, samples, num_samples, h_out, stream);
  }
  void device_ray_gains(const ObservationListsView& lists, const RayGainQuery* queries, std::uint32_t num_queries,
                        float* gain_out, void* stream) const override {
    smith2018::device_ray_gains(pair_function(), lists, queries, num_queries, gain_out, stream);
  }
#endif

 private:
  ParameterSet params_;
};

}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Heuristic, reconplan::Smith2018Heuristic, "smith2018",
                        "Smith et al. 2018 pairwise reconstructability w1(a)w2(d)w3(a)cos(theta) (Eq. 2-6)")
