// A tour plugin that throws what C++ allows but no plugin should: an int, from the constructor,
// setup() or solve() (parameter `throw_in`: none, construct, setup, solve). The registry and
// call_plugin() must turn it into one error naming the plugin instead of std::terminate.
#include <string>

#include "reconplan/plugin/plugin.h"
#include "reconplan/tour/tour_solver.h"

namespace {

class ThrowingTour : public reconplan::TourSolver {
 public:
  static reconplan::ParameterSchema schema() {
    reconplan::ParameterSchema s;
    s.text("throw_in", "none").one_of({"none", "construct", "setup", "solve"}).describe("where to throw an int");
    return s;
  }

  explicit ThrowingTour(const reconplan::ParameterSet& params) : where_(params.get_string("throw_in")) {
    if (where_ == "construct") throw 42;
  }
  void setup(const reconplan::TourProblem&) override {
    if (where_ == "setup") throw 42;
  }
  reconplan::TourResult solve(const reconplan::Termination&) override {
    if (where_ == "solve") throw 42;
    return {};
  }

 private:
  std::string where_;
};

}  // namespace

RECONPLAN_EXPORT_PLUGIN(reconplan::TourSolver, ThrowingTour, "throwing", "throws an int (test plugin)")
