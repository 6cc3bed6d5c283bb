// Heuristic plugin `pair_count`, an example of a heuristic in one folder outside core/ and
// plugins/ (tests/example_plugins): c(s, V1, V2) = 1 for every pair of views that see s from
// closer than d_max, so h(s) = n(n − 1)/2 for a sample that n views see. Nothing weighs parallax,
// distance or angle, which is what makes its figures predictable: the test checks them.
#include "reconplan/config/option_schema.h"
#include "reconplan/engine/pair_heuristic.h"
#include "reconplan/plugin/plugin.h"

namespace reconplan {
namespace {

struct PairCount {
  float max_distance_m = 50.0f;
  RECONPLAN_HD float operator()(const ObservationRay& a, const ObservationRay& b) const {
    return a.distance_m < max_distance_m && b.distance_m < max_distance_m ? 1.0f : 0.0f;
  }
};

class PairCountHeuristic final : public PairHeuristic<PairCount> {
 public:
  static ParameterSchema schema() { return reach_option_schema().schema(); }

  explicit PairCountHeuristic(const ParameterSet& params) : params_(params) {}

  void setup(const Camera& camera) override {
    const double d_max = resolve_max_distance(params_, camera);
    set_pair(PairCount{static_cast<float>(d_max)}, d_max);
  }

 private:
  ParameterSet params_;  ///< for resolve_max_distance's errors at the key's location
};

}  // namespace
}  // namespace reconplan

RECONPLAN_EXPORT_PLUGIN(reconplan::Heuristic, reconplan::PairCountHeuristic, "pair_count",
                        "example: h(s) = the number of pairs of views that see s within d_max")
