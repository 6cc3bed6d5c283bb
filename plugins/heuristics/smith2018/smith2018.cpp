// Heuristic plugin `smith2018`: the reconstructability heuristic of Smith et al. 2018 (Eq. 2-6).
#include <numbers>

#include "reconplan/engine/pair_heuristic.h"
#include "reconplan/config/option_schema.h"
#include "reconplan/plugin/plugin.h"
#include "smith2018_device.h"

namespace reconplan {

class Smith2018Heuristic final : public PairHeuristic<smith2018::Pair> {
 public:
  struct Options : ReachOptions {
    double k1 = 32.0;
    double alpha1_deg = 180.0 / 16.0;
    double k3 = 8.0;
    double alpha3_deg = 45.0;
  };
  static const OptionSchema<Options>& options_schema() {
    static const OptionSchema<Options> schema = [] {
      OptionSchema<Options> s;
      s.field("k1", &Options::k1).min(0.0).with_unit("1/rad").describe("steepness of the triangulation logistic w1 (Eq. 3)");
      s.field("alpha1_deg", &Options::alpha1_deg).range(0.0, 180.0).with_unit("deg").describe("midpoint of w1 (pi/16)");
      s.field("k3", &Options::k3).min(0.0).with_unit("1/rad").describe("steepness of the matchability logistic w3 (Eq. 5)");
      s.field("alpha3_deg", &Options::alpha3_deg).range(0.0, 180.0).with_unit("deg").describe("midpoint of w3 (pi/4)");
      s.include(reach_option_schema());
      return s;
    }();
    return schema;
  }
  static ParameterSchema schema() { return options_schema().schema(); }

  explicit Smith2018Heuristic(const ParameterSet& params) : params_(params), options_(options_schema().read(params)) {}

  void setup(const Camera& camera) override {
    const double d_max = resolve_max_distance(params_, camera);
    smith2018::Pair pair;
    pair.params.k1 = static_cast<float>(options_.k1);
    pair.params.alpha1_rad = static_cast<float>(options_.alpha1_deg * std::numbers::pi / 180.0);
    pair.params.k3 = static_cast<float>(options_.k3);
    pair.params.alpha3_rad = static_cast<float>(options_.alpha3_deg * std::numbers::pi / 180.0);
    pair.params.inv_max_distance = static_cast<float>(1.0 / d_max);
    set_pair(pair, d_max);
  }

#if defined(RECONPLAN_WITH_CUDA)
  HeuristicSpecs specs() const override { return {.has_device_code = true}; }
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
  ParameterSet params_;  ///< for resolve_max_distance's errors at the key's location
  Options options_;
};

}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Heuristic, reconplan::Smith2018Heuristic, "smith2018",
                        "Smith et al. 2018 pairwise reconstructability w1(a)w2(d)w3(a)cos(theta) (Eq. 2-6)")
