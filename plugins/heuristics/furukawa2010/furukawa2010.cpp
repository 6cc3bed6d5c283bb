// Heuristic plugin `furukawa2010`: Smith et al.'s heuristic with the parallax weighting of
// Furukawa et al. 2010 (CMVS) in place of w1·w3 (formula and source in furukawa2010_math.h).
//
// | parameter      | default | unit | meaning                                                     |
// |----------------|---------|------|-------------------------------------------------------------|
// | peak_deg       | 20      | deg  | parallax angle of maximal weight α0                          |
// | sigma_low_deg  | 5       | deg  | Gaussian width below the peak                                |
// | sigma_high_deg | 15      | deg  | Gaussian width above the peak                                |
// | max_distance_m | 50      | m    | d_max of w2 (Eq. 4); 0 derives it from target_gsd_m          |
// | target_gsd_m   | 0       | m    | GSD whose distance is d_max (used when max_distance_m = 0)    |
#include <numbers>

#include "furukawa2010_device.h"
#include "reconplan/engine/pair_heuristic.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {

class Furukawa2010Heuristic final : public PairHeuristic<furukawa2010::Pair> {
 public:
  static ParameterSchema schema() {
    ParameterSchema s;
    s.real("peak_deg", 20.0).range(0.0, 180.0).with_unit("deg").describe("parallax angle of maximal weight");
    s.real("sigma_low_deg", 5.0).range(1e-3, 180.0).with_unit("deg").describe("Gaussian width below the peak");
    s.real("sigma_high_deg", 15.0).range(1e-3, 180.0).with_unit("deg").describe("Gaussian width above the peak");
    add_reach_parameters(s);
    return s;
  }

  explicit Furukawa2010Heuristic(const ParameterSet& params) : params_(params) {}

  void setup(const Camera& camera) override {
    const double d_max = resolve_max_distance(params_, camera);
    constexpr double kRad = std::numbers::pi / 180.0;
    furukawa2010::Pair pair;
    pair.params = furukawa2010::make_params(static_cast<float>(params_.get_real("peak_deg") * kRad),
                                            static_cast<float>(params_.get_real("sigma_low_deg") * kRad),
                                            static_cast<float>(params_.get_real("sigma_high_deg") * kRad),
                                            static_cast<float>(d_max));
    set_pair(pair, d_max);
  }

#if defined(RECONPLAN_WITH_CUDA)
  bool has_device_code() const override { return true; }
  void device_sample_values(const ObservationListsView& lists, const std::uint32_t* samples,
                            std::uint32_t num_samples, float* h_out, void* stream) const override {
    furukawa2010::device_sample_values(pair_function(), lists, samples, num_samples, h_out, stream);
  }
  void device_ray_gains(const ObservationListsView& lists, const RayGainQuery* queries, std::uint32_t num_queries,
                        float* gain_out, void* stream) const override {
    furukawa2010::device_ray_gains(pair_function(), lists, queries, num_queries, gain_out, stream);
  }
#endif

 private:
  ParameterSet params_;
};

}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Heuristic, reconplan::Furukawa2010Heuristic, "furukawa2010",
                        "Smith et al. 2018 heuristic with the CMVS parallax weighting of Furukawa et al. 2010")
