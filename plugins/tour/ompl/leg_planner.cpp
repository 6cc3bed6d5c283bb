#include "leg_planner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <spdlog/spdlog.h>

#include "reconplan/util/error.h"

namespace reconplan {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Vec3d to_vec(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return Vec3d(v->values[0], v->values[1], v->values[2]);
}

class AirspaceMotionValidator final : public ob::MotionValidator {
 public:
  AirspaceMotionValidator(const ob::SpaceInformationPtr& si, const Airspace& airspace)
      : ob::MotionValidator(si), airspace_(airspace) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = airspace_.is_segment_safe(to_vec(s1), to_vec(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  // The last valid state by bisection on is_segment_safe (used by some planners).
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    const Vec3d a = to_vec(s1), b = to_vec(s2);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 20; ++i) {
      const double mid = 0.5 * (lo + hi);
      (airspace_.is_segment_safe(a, a + mid * (b - a)) ? lo : hi) = mid;
    }
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const Airspace& airspace_;
};

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::map<std::string, PlannerFactory>& planner_table() {
  static const std::map<std::string, PlannerFactory> table{
      {"PRM", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRM>(si); }},
      {"PRMstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRMstar>(si); }},
      {"LazyPRM", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LazyPRM>(si); }},
      {"LazyPRMstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LazyPRMstar>(si); }},
      {"RRT", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRT>(si); }},
      {"RRTConnect", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); }},
      {"RRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTstar>(si); }},
      {"InformedRRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::InformedRRTstar>(si); }},
      {"BITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::BITstar>(si); }},
  };
  return table;
}

// OMPL draws every seed from one global generator that can be seeded once, before first use.
void seed_ompl_once(std::uint64_t seed) {
  static std::once_flag once;
  static std::uint64_t first_seed = 0;
  std::call_once(once, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed == 0 ? 1 : seed));
    first_seed = seed;
  });
  if (seed != first_seed) {
    spdlog::debug("ompl: the OMPL random generator was seeded with {} earlier in this process; seed {} is not applied",
                  first_seed, seed);
  }
}

}  // namespace

struct LegPlanner::Impl {
  const Airspace& airspace;
  std::string name;
  bool roadmap = false;
  double query_time_s = 1.0;
  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
  ob::PlannerPtr planner;  // the shared roadmap planner (roadmap planners only)

  Impl(const Airspace& a, std::string n, double t) : airspace(a), name(std::move(n)), query_time_s(t) {}

  std::vector<Vec3d> shortcut(const std::vector<Vec3d>& path) const {
    if (path.size() <= 2) return path;
    std::vector<Vec3d> out{path.front()};
    std::size_t i = 0;
    while (i + 1 < path.size()) {
      std::size_t j = path.size() - 1;
      while (j > i + 1 && !airspace.is_segment_safe(path[i], path[j])) --j;
      out.push_back(path[j]);
      i = j;
    }
    return out;
  }
};

const std::vector<std::string>& LegPlanner::planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, factory] : planner_table()) n.push_back(name);
    return n;
  }();
  return names;
}

bool LegPlanner::is_roadmap_planner(const std::string& name) {
  return name == "PRM" || name == "PRMstar" || name == "LazyPRM" || name == "LazyPRMstar";
}

LegPlanner::LegPlanner(const Airspace& airspace, const std::string& planner, double query_time_s, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(airspace, planner, query_time_s)) {
  if (!planner_table().count(planner)) {
    std::string names;
    for (const auto& n : planner_names()) names += (names.empty() ? "" : ", ") + n;
    throw ConfigError("tour 'ompl': unknown planner '" + planner + "'; known planners: " + names);
  }
  seed_ompl_once(seed);
  const Box3d bounds = airspace.bounds();
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite()) {
    throw InputError("tour 'ompl': the airspace has empty or infinite bounds; OMPL needs a bounded space");
  }
  impl_->space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds b(3);
  for (int i = 0; i < 3; ++i) {
    b.setLow(i, bounds.min()[i]);
    b.setHigh(i, bounds.max()[i]);
  }
  impl_->space->setBounds(b);
  impl_->si = std::make_shared<ob::SpaceInformation>(impl_->space);
  impl_->si->setStateValidityChecker([&airspace](const ob::State* s) { return airspace.is_safe(to_vec(s)); });
  impl_->si->setMotionValidator(std::make_shared<AirspaceMotionValidator>(impl_->si, airspace));
  impl_->si->setup();
  impl_->roadmap = is_roadmap_planner(planner);
  if (impl_->roadmap) {
    impl_->planner = planner_table().at(planner)(impl_->si);
  }
}

LegPlanner::~LegPlanner() = default;

std::optional<std::vector<Vec3d>> LegPlanner::plan(const Vec3d& a, const Vec3d& b) {
  ++queries_;
  if (!impl_->airspace.is_safe(a) || !impl_->airspace.is_safe(b)) {
    ++failures_;
    return std::nullopt;
  }
  ob::ScopedState<ob::RealVectorStateSpace> start(impl_->space), goal(impl_->space);
  for (int i = 0; i < 3; ++i) {
    start[i] = a[i];
    goal[i] = b[i];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(impl_->si);
  pdef->setStartAndGoalStates(start, goal);
  // Any path satisfies the objective: the first one found is returned and then shortened, so a
  // query never runs to its time limit when a path exists.
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(impl_->si);
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner = impl_->roadmap ? impl_->planner : planner_table().at(impl_->name)(impl_->si);
  planner->setProblemDefinition(pdef);
  if (!planner->isSetup()) planner->setup();
  const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(impl_->query_time_s), ob::exactSolnPlannerTerminationCondition(pdef));
  planner->solve(ptc);
  std::optional<std::vector<Vec3d>> result;
  if (pdef->hasExactSolution()) {
    const auto path = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
    std::vector<Vec3d> points;
    for (const ob::State* s : path->getStates()) points.push_back(to_vec(s));
    points.front() = a;
    points.back() = b;
    points = impl_->shortcut(points);
    bool safe = true;
    for (std::size_t i = 1; i < points.size() && safe; ++i) safe = impl_->airspace.is_segment_safe(points[i - 1], points[i]);
    if (safe) result = std::move(points);
  }
  if (impl_->roadmap) {
    // Keep the roadmap, forget this query's start and goal bookkeeping.
    if (auto* prm = dynamic_cast<og::PRM*>(planner.get())) prm->clearQuery();
    if (auto* lazy = dynamic_cast<og::LazyPRM*>(planner.get())) lazy->clearQuery();
  }
  if (!result) ++failures_;
  return result;
}

std::size_t LegPlanner::roadmap_vertices() const {
  if (!impl_->roadmap) return 0;
  ob::PlannerData data(impl_->si);
  impl_->planner->getPlannerData(data);
  return data.numVertices();
}

}  // namespace reconplan
