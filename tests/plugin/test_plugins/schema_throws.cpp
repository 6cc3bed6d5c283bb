// A tour plugin whose schema() throws an int: discovery must report it as a problem of this file,
// and a config asking for the plugin must get an error that says why it is missing.
#include "reconplan/plugin/plugin.h"
#include "reconplan/tour/tour_solver.h"

namespace {

class SchemaThrows : public reconplan::TourSolver {
 public:
  static reconplan::ParameterSchema schema() { throw 7; }
  explicit SchemaThrows(const reconplan::ParameterSet&) {}
  void setup(const reconplan::TourProblem&) override {}
  reconplan::TourResult solve(const reconplan::Termination&) override { return {}; }
};

}  // namespace

RECONPLAN_EXPORT_PLUGIN(reconplan::TourSolver, SchemaThrows, "schema_throws", "schema() throws (test plugin)")
