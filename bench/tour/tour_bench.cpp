// Benchmark of the tour plugins and the trajectory stage on random views over a 110 × 110 m
// block with box buildings: tour length against the Held-Karp 1-tree lower bound (and the
// optimum on a small instance), solve time, rerouted legs, flights and estimated flight time.
//   reconplan_tour_bench [--views 600,1000] [--seed 1] [--z 20,50] [--json out.json]
// With --views-file PLAN/views.csv (or .json) it times only the two_opt plugin, with its defaults,
// on those views (a district's or a city's: the tour stage of a large plan without the plan), from
// a home at the south-west corner of their bounding box at the lowest view's height.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "reconplan/io/view_io.h"
#include "reconplan/plugin/plugin_registry.h"
#include "reconplan/tour/tour_bounds.h"
#include "reconplan/tour/tour_legs.h"
#include "reconplan/tour/tour_solver.h"
#include "reconplan/trajectory/home.h"
#include "reconplan/trajectory/trajectory.h"

namespace reconplan {
namespace {

// Air over the block with buildings (boxes standing on the ground), exact clearance.
class BlockAirspace final : public Airspace {
 public:
  BlockAirspace(Box3d air, std::vector<Box3d> buildings) : air_(air), buildings_(std::move(buildings)) {}
  bool is_safe(const Vec3d& p) const override { return clearance(p) > 0.0; }
  double clearance(const Vec3d& p) const override {
    double c = std::min((p - air_.min()).minCoeff(), (air_.max() - p).minCoeff());
    for (const Box3d& b : buildings_) {
      const Vec3d outside = (b.min() - p).cwiseMax(p - b.max());
      c = std::min(c, outside.maxCoeff() > 0.0 ? outside.cwiseMax(0.0).norm() : outside.maxCoeff());
    }
    return c;
  }
  Box3d bounds() const override { return air_; }
  double ground_height(const Vec2d&) const override { return air_.min().z(); }
  std::string description() const override { return "bench block"; }

 private:
  Box3d air_;
  std::vector<Box3d> buildings_;
};

BlockAirspace make_block(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> height(15.0, 42.0);
  std::vector<Box3d> buildings;
  // A 4 × 4 grid of buildings (18 m footprints, 2.5 m safety margin included) with streets.
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Vec3d lo(8.0 + 26.0 * i, 8.0 + 26.0 * j, -1.0);
      buildings.emplace_back(lo, lo + Vec3d(18.0, 18.0, 1.0 + height(rng)));
    }
  }
  return BlockAirspace(Box3d(Vec3d(-10, -10, 0), Vec3d(120, 120, 60)), std::move(buildings));
}

std::vector<ViewPose> random_views(const Airspace& airspace, std::size_t n, std::uint64_t seed, double z_min = 20.0,
                                   double z_max = 50.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(0.0, 110.0), z(z_min, z_max), yaw(0.0, 360.0), pitch(-90.0, -20.0);
  std::vector<ViewPose> views;
  while (views.size() < n) {
    ViewPose v;
    v.position = Vec3d(xy(rng), xy(rng), z(rng));
    v.yaw_deg = yaw(rng);
    v.pitch_deg = pitch(rng);
    if (airspace.clearance(v.position) > 0.5) views.push_back(v);
  }
  return views;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

nlohmann::json run_solver(const PluginRegistry& registry, const std::string& name, const TourProblem& problem,
                          const std::vector<ViewPose>& views, double bound) {
  const PluginInfo& info = registry.get(PluginKind::Tour, name);
  auto solver = registry.create<TourSolver>(name, default_parameters(info.schema, "tour '" + name + "'"));
  auto t0 = std::chrono::steady_clock::now();
  solver->setup(problem);
  const TourResult tour = solver->solve(Termination{});
  const double tour_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const Trajectory trajectory = plan_trajectory(views, tour, problem.airspace, problem.home, {}, {});
  const double trajectory_s = seconds_since(t0);
  return {{"solver", name},
          {"tour_length_m", tour.length_m},
          {"gap_to_bound", tour.length_m / bound - 1.0},
          {"solve_time_s", tour_s},
          {"tour_rerouted_legs", tour.rerouted_legs},
          {"tour_unsafe_legs", tour.details.value("num_unsafe_legs", std::size_t{0})},
          {"trajectory_time_s", trajectory_s},
          {"trajectory_routed_legs", trajectory.details.at("routed_legs")},
          {"spline_rerouted_legs", trajectory.details.at("spline_rerouted_legs")},
          {"polyline_legs", trajectory.details.at("polyline_legs")},
          {"flights", trajectory.flights.size()},
          {"path_length_m", trajectory.distance_m},
          {"estimated_flight_time_min", trajectory.duration_s / 60.0}};
}

/// The two_opt plugin's tour of the views in `path` (no airspace: straight legs), timed.
int time_views_file(const PluginRegistry& registry, const std::string& path, std::uint64_t seed,
                    const std::string& json_path) {
  const std::vector<ViewPose> views = read_views(path);
  TourProblem problem;
  Vec3d low = views.empty() ? Vec3d::Zero() : views.front().position;
  for (const auto& v : views) {
    problem.stops.push_back(v.position);
    low = low.cwiseMin(v.position);
  }
  problem.home = low;
  problem.seed = seed;
  auto solver = registry.create<TourSolver>(
      "two_opt", default_parameters(registry.get(PluginKind::Tour, "two_opt").schema, "tour 'two_opt'"));
  const auto t0 = std::chrono::steady_clock::now();
  solver->setup(problem);
  const TourResult tour = solver->solve(Termination{});
  const double seconds = seconds_since(t0);
  std::printf("%s: %zu views, two_opt tour %.1f m in %.2f s (%d restarts)\n", path.c_str(), views.size(), tour.length_m,
              seconds, tour.details.value("restarts_run", 0));
  if (!json_path.empty()) {
    std::ofstream(json_path) << nlohmann::json{{"views_file", path}, {"views", views.size()}, {"tour_length_m", tour.length_m},
                                               {"solve_time_s", seconds}, {"details", tour.details}}
                                    .dump(2)
                             << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace reconplan

int main(int argc, char** argv) {
  using namespace reconplan;
  std::vector<std::size_t> sizes{600, 1000};
  std::uint64_t seed = 1;
  std::string json_path, views_file;
  double z_min = 20.0, z_max = 50.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--views") {
      sizes.clear();
      std::stringstream ss(value);
      std::string item;
      while (std::getline(ss, item, ',')) sizes.push_back(std::stoul(item));
    } else if (key == "--seed") {
      seed = std::stoull(value);
    } else if (key == "--z") {
      const auto comma = value.find(',');
      if (comma == std::string::npos) {
        std::fprintf(stderr, "--z expects MIN,MAX (metres)\n");
        return 2;
      }
      z_min = std::stod(value.substr(0, comma));
      z_max = std::stod(value.substr(comma + 1));
    } else if (key == "--json") {
      json_path = value;
    } else if (key == "--views-file") {
      views_file = value;
    } else {
      std::fprintf(stderr, "usage: %s [--views 600,1000] [--seed 1] [--z 20,50] [--json out.json] [--views-file views.csv]\n",
                   argv[0]);
      return 2;
    }
  }
  spdlog::set_level(spdlog::level::warn);
  try {
    const PluginRegistry registry = PluginRegistry::discover();
    if (!views_file.empty()) return time_views_file(registry, views_file, seed, json_path);
    const BlockAirspace airspace = make_block(seed);
    const Vec3d home = auto_home(airspace);
    nlohmann::json report{{"scene", "110 x 110 m block, 16 box buildings 15-42 m"},
                          {"view_height_m", {z_min, z_max}},
                          {"home", {home.x(), home.y(), home.z()}},
                          {"runs", nlohmann::json::array()}};
    // Small instance: the optimum by dynamic programming (straight-line costs, no airspace).
    {
      const auto views = random_views(airspace, 11, seed);
      TourProblem problem;
      for (const auto& v : views) problem.stops.push_back(v.position);
      problem.home = home;
      problem.seed = seed;
      const auto nodes = tour_nodes(problem);
      const auto optimum = tsp::tour_cost(tsp::optimal_tour(nodes.size(), tsp::euclidean_cost(nodes)), tsp::euclidean_cost(nodes));
      auto solver = registry.create<TourSolver>(
          "two_opt", default_parameters(registry.get(PluginKind::Tour, "two_opt").schema, "tour 'two_opt'"));
      solver->setup(problem);
      const double found = solver->solve(Termination{}).length_m;
      report["small_instance"] = {{"views", views.size()}, {"optimum_m", optimum}, {"two_opt_m", found},
                                  {"gap", found / optimum - 1.0}};
      std::printf("11 views: optimum %.1f m, two_opt %.1f m (gap %.2f %%)\n", optimum, found, 100.0 * (found / optimum - 1.0));
    }
    std::printf("%6s %8s %10s %10s %7s %8s %7s %7s %9s %7s %7s %8s %8s %7s %9s\n", "views", "solver", "bound_m", "tour_m", "gap%",
                "solve_s", "unsafe", "rerout", "traj_s", "routed", "spl_rr", "polyln", "path_m", "flights", "t1_min");
    for (std::size_t n : sizes) {
      const auto views = random_views(airspace, n, seed + n, z_min, z_max);
      TourProblem problem;
      for (const auto& v : views) problem.stops.push_back(v.position);
      problem.home = home;
      problem.airspace = &airspace;
      problem.seed = seed;
      auto t0 = std::chrono::steady_clock::now();
      const double bound = tsp::one_tree_lower_bound(tour_nodes(problem), 100);
      const double bound_s = seconds_since(t0);
      for (const std::string solver : {"two_opt", "ompl"}) {
        nlohmann::json run = run_solver(registry, solver, problem, views, bound);
        run["views"] = n;
        run["lower_bound_m"] = bound;
        run["lower_bound_time_s"] = bound_s;
        std::printf("%6zu %8s %10.1f %10.1f %7.2f %8.3f %7zu %7zu %9.2f %7zu %7zu %8zu %8.0f %7zu %9.1f\n", n, solver.c_str(), bound,
                    run["tour_length_m"].get<double>(), 100.0 * run["gap_to_bound"].get<double>(),
                    run["solve_time_s"].get<double>(), run["tour_unsafe_legs"].get<std::size_t>(),
                    run["tour_rerouted_legs"].get<std::size_t>(),
                    run["trajectory_time_s"].get<double>(), run["trajectory_routed_legs"].get<std::size_t>(),
                    run["spline_rerouted_legs"].get<std::size_t>(), run["polyline_legs"].get<std::size_t>(),
                    run["path_length_m"].get<double>(), run["flights"].get<std::size_t>(),
                    run["estimated_flight_time_min"].get<double>());
        std::fflush(stdout);
        report["runs"].push_back(std::move(run));
      }
    }
    if (!json_path.empty()) std::ofstream(json_path) << report.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reconplan_tour_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
