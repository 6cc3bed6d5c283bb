// Heuristic plugin `furukawa2010`: Smith et al.'s heuristic with the parallax weighting of
// Furukawa et al. 2010 (CMVS) in place of w1·w3 (formula and source in furukawa2010_math.h).
#include <numbers>

#include "furukawa2010_device.h"
#include "reconplan/engine/pair_heuristic.h"
#include "reconplan/config/option_schema.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {

class Furukawa2010Heuristic final : public PairHeuristic<furukawa2010::Pair> {
 public:
  struct Options : ReachOptions {
    double peak_deg = 20.0;
    double sigma_low_deg = 5.0;
    double sigma_high_deg = 15.0;
  };
  static const OptionSchema<Options>& options_schema() {
    static const OptionSchema<Options> schema = [] {
      OptionSchema<Options> s;
      s.field("peak_deg", &Options::peak_deg).range(0.0, 180.0).with_unit("deg").describe("parallax angle of maximal weight");
      s.field("sigma_low_deg", &Options::sigma_low_deg).range(1e-3, 180.0).with_unit("deg")
          .describe("Gaussian width below the peak");
      s.field("sigma_high_deg", &Options::sigma_high_deg).range(1e-3, 180.0).with_unit("deg")
          .describe("Gaussian width above the peak");
      s.include(reach_option_schema());
      return s;
    }();
    return schema;
  }
  static ParameterSchema schema() { return options_schema().schema(); }

  explicit Furukawa2010Heuristic(const ParameterSet& params) : params_(params), options_(options_schema().read(params)) {}

  void setup(const Camera& camera) override {
    const double d_max = resolve_max_distance(params_, camera);
    constexpr double kRad = std::numbers::pi / 180.0;
    furukawa2010::Pair pair;
    pair.params = furukawa2010::make_params(static_cast<float>(options_.peak_deg * kRad),
                                            static_cast<float>(options_.sigma_low_deg * kRad),
                                            static_cast<float>(options_.sigma_high_deg * kRad),
                                            static_cast<float>(d_max));
    set_pair(pair, d_max);
  }

#if defined(RECONPLAN_WITH_CUDA)
  HeuristicSpecs specs() const override { return {.has_device_code = true}; }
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
  ParameterSet params_;  ///< for resolve_max_distance's errors at the key's location
  Options options_;
};

}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Heuristic, reconplan::Furukawa2010Heuristic, "furukawa2010",
                        "Smith et al. 2018 heuristic with the CMVS parallax weighting of Furukawa et al. 2010")
