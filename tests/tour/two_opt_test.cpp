// The shared tour local search (core/reconplan/tour/two_opt.h) and its reference values.
#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "reconplan/tour/tour_bounds.h"
#include "reconplan/tour/two_opt.h"
#include "reconplan/util/error.h"

namespace reconplan::tsp {
namespace {

std::vector<Vec3d> random_nodes(std::size_t n, std::uint64_t seed, double extent = 110.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(0.0, extent), z(20.0, 50.0);
  std::vector<Vec3d> nodes;
  for (std::size_t i = 0; i < n; ++i) nodes.emplace_back(xy(rng), xy(rng), z(rng));
  return nodes;
}

// Independent reference: every permutation of the stops (node 0 fixed).
double brute_force_optimum(const std::vector<Vec3d>& nodes) {
  const auto cost = euclidean_cost(nodes);
  Tour tour(nodes.size());
  std::iota(tour.begin(), tour.end(), 0u);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, tour_cost(tour, cost));
  } while (std::next_permutation(tour.begin() + 1, tour.end()));
  return best;
}

TEST(TwoOpt, MatchesBruteForceOnSmallInstances) {
  // Up to 8 stops plus home: 2-opt + Or-opt with a few restarts finds the optimum.
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const std::size_t stops = 4 + seed % 5;  // 4..8
    const auto nodes = random_nodes(stops + 1, seed);
    LocalSearchOptions options;
    options.restarts = 8;
    options.seed = seed;
    const auto result = improve_tour(nodes, euclidean_cost(nodes), options);
    ASSERT_TRUE(is_valid_tour(result.tour, nodes.size()));
    EXPECT_NEAR(result.cost, brute_force_optimum(nodes), 1e-6) << "seed " << seed << ", " << stops << " stops";
    EXPECT_NEAR(result.cost, tour_cost(result.tour, euclidean_cost(nodes)), 1e-9);
  }
}

TEST(TwoOpt, HeldKarpOptimumAgreesWithBruteForce) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto nodes = random_nodes(8, 100 + seed);
    const auto tour = optimal_tour(nodes.size(), euclidean_cost(nodes));
    ASSERT_TRUE(is_valid_tour(tour, nodes.size()));
    EXPECT_NEAR(tour_cost(tour, euclidean_cost(nodes)), brute_force_optimum(nodes), 1e-6);
  }
}

TEST(TwoOpt, BeatsNearestNeighbourOnRandomInstances) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto nodes = random_nodes(300, seed);
    const auto cost = euclidean_cost(nodes);
    const double nn = tour_cost(nearest_neighbour_tour(nodes), cost);
    LocalSearchOptions options;
    options.restarts = 3;
    options.seed = seed;
    const auto result = improve_tour(nodes, cost, options);
    ASSERT_TRUE(is_valid_tour(result.tour, nodes.size()));
    // Nearest neighbour is typically 20-25 % above optimal, 2-opt + Or-opt about 5 %.
    EXPECT_LT(result.cost, 0.92 * nn) << "seed " << seed;
    EXPECT_GE(result.cost, one_tree_lower_bound(nodes, 50) - 1e-6);
  }
}

TEST(TwoOpt, TwoOptAloneNeverLengthensAndRemovesCrossings) {
  const auto nodes = random_nodes(200, 7);
  const auto cost = euclidean_cost(nodes);
  std::mt19937_64 rng(3);
  Tour tour(nodes.size());
  std::iota(tour.begin(), tour.end(), 0u);
  std::shuffle(tour.begin() + 1, tour.end(), rng);
  const double before = tour_cost(tour, cost);
  const auto lists = nearest_neighbour_lists(nodes, static_cast<int>(nodes.size() - 1));
  const auto moves = two_opt(tour, cost, nodes, lists);
  ASSERT_TRUE(is_valid_tour(tour, nodes.size()));
  EXPECT_GT(moves, 0u);
  EXPECT_LT(tour_cost(tour, cost), 0.5 * before);
  // With complete neighbour lists the result is 2-optimal: no pair of legs can be exchanged.
  for (std::size_t i = 0; i < tour.size(); ++i) {
    for (std::size_t j = i + 2; j < tour.size(); ++j) {
      const auto a = tour[i], b = tour[(i + 1) % tour.size()], c = tour[j], d = tour[(j + 1) % tour.size()];
      if (a == d) continue;
      EXPECT_LE(cost(a, b) + cost(c, d), cost(a, c) + cost(b, d) + 1e-6);
    }
  }
}

TEST(TwoOpt, OrOptNeverLengthensATour) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto nodes = random_nodes(5 + seed * 7, seed);
    const auto cost = euclidean_cost(nodes);
    std::mt19937_64 rng(seed);
    Tour tour(nodes.size());
    std::iota(tour.begin(), tour.end(), 0u);
    std::shuffle(tour.begin() + 1, tour.end(), rng);
    const auto lists = nearest_neighbour_lists(nodes, 8);
    const double before = tour_cost(tour, cost);
    or_opt(tour, cost, nodes, lists, 3);
    ASSERT_TRUE(is_valid_tour(tour, nodes.size()));
    EXPECT_LE(tour_cost(tour, cost), before + 1e-9) << "seed " << seed;
    // Applied to a 2-optimal tour it still never lengthens it.
    two_opt(tour, cost, nodes, lists);
    const double two_optimal = tour_cost(tour, cost);
    or_opt(tour, cost, nodes, lists, 3);
    EXPECT_LE(tour_cost(tour, cost), two_optimal + 1e-9) << "seed " << seed;
  }
}

TEST(TwoOpt, OrOptRepairsAMisplacedStop) {
  // Points on a line, one visited out of place: moving it back is a single Or-opt move.
  std::vector<Vec3d> nodes;
  for (int i = 0; i < 10; ++i) nodes.emplace_back(10.0 * i, 0.0, 30.0);
  for (int i = 9; i >= 1; --i) nodes.emplace_back(10.0 * i, 5.0, 30.0);
  const auto cost = euclidean_cost(nodes);
  Tour tour(nodes.size());
  std::iota(tour.begin(), tour.end(), 0u);
  std::swap(tour[3], tour[15]);  // two far-apart stops exchanged
  const double before = tour_cost(tour, cost);
  const auto moves = or_opt(tour, cost, nodes, nearest_neighbour_lists(nodes, 6), 3);
  EXPECT_GT(moves, 0u);
  EXPECT_LT(tour_cost(tour, cost), before - 10.0);
}

TEST(TwoOpt, DeterministicForASeedAndStartsAtHome) {
  const auto nodes = random_nodes(150, 11);
  LocalSearchOptions options;
  options.restarts = 4;
  options.seed = 42;
  options.start = StartTour::Random;
  const auto a = improve_tour(nodes, euclidean_cost(nodes), options);
  const auto b = improve_tour(nodes, euclidean_cost(nodes), options);
  EXPECT_EQ(a.tour, b.tour);
  EXPECT_EQ(a.tour.front(), 0u);
  EXPECT_EQ(a.restarts_run, 4);
  EXPECT_EQ(a.restart_costs.size(), 4u);
  EXPECT_DOUBLE_EQ(a.cost, *std::min_element(a.restart_costs.begin(), a.restart_costs.end()));
}

TEST(TwoOpt, ThousandViewsWellUnderASecond) {
  // Not a timing assertion (benchmarks do that): checks that a large instance completes with a
  // sensible result; the test's own time limit catches a quadratic-per-move regression.
  const auto nodes = random_nodes(1001, 5);
  LocalSearchOptions options;
  options.restarts = 2;
  const auto result = improve_tour(nodes, euclidean_cost(nodes), options);
  ASSERT_TRUE(is_valid_tour(result.tour, nodes.size()));
  const double bound = one_tree_lower_bound(nodes, 30);
  EXPECT_LT(result.cost, 1.15 * bound);
  EXPECT_GT(result.cost, bound);
}

TEST(TourBounds, BoundsAreBelowTheOptimumAndTight) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto nodes = random_nodes(10, seed + 50);
    const double optimum = tour_cost(optimal_tour(nodes.size(), euclidean_cost(nodes)), euclidean_cost(nodes));
    const double mst = minimum_spanning_tree_length(nodes);
    const double one_tree = one_tree_lower_bound(nodes, 200);
    EXPECT_LE(mst, optimum + 1e-9);
    EXPECT_LE(one_tree, optimum + 1e-6);
    EXPECT_GE(one_tree, mst - 1e-9);
    EXPECT_GT(one_tree, 0.85 * optimum);  // Held-Karp bounds are typically within a few percent
  }
}

TEST(TourBounds, ExactSolverRejectsLargeInstances) {
  const auto nodes = random_nodes(kMaxExactNodes + 1, 1);
  EXPECT_THROW(optimal_tour(nodes.size(), euclidean_cost(nodes)), Error);
}

TEST(TwoOpt, RejectsBadOptions) {
  LocalSearchOptions options;
  options.restarts = 0;
  EXPECT_THROW(options.check(), ConfigError);
  options.restarts = 1;
  options.neighbours = 0;
  EXPECT_THROW(options.check(), ConfigError);
}

}  // namespace
}  // namespace reconplan::tsp
