#pragma once
// Local search for the closed tour (TSP) through the home position and the views, shared by the
// tour plugins: random-restart 2-opt followed by Or-opt moves (§4.4 of Smith et al. 2018 uses
// random-restart 2-opt). Both move types use neighbour lists (the k nearest nodes) and 2-opt uses
// don't-look bits, so a pass over 1,000+ nodes costs O(n·k) cost evaluations instead of O(n²).
//
// Node 0 is the depot (home); nodes 1..n are the stops. The cost function must be symmetric and
// bounded below by the straight-line distance between the node positions (true for Euclidean
// legs and for collision-free path lengths); the bound lets the search prune neighbour lists.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reconplan/geometry/types.h"
#include "reconplan/util/termination.h"

namespace reconplan::tsp {

/// Symmetric cost of the leg between two nodes (0 = depot).
using CostFunction = std::function<double(std::uint32_t, std::uint32_t)>;

/// A closed tour as the sequence of nodes, starting with the depot 0, without repeating it.
using Tour = std::vector<std::uint32_t>;

enum class StartTour {
  NearestNeighbour,  ///< restart 0 from the depot, later restarts from a random node
  Random,            ///< restart 0 nearest neighbour from the depot, later ones random permutations
};

struct LocalSearchOptions {
  int restarts = 8;               ///< independent starts; the best tour is kept
  std::uint64_t seed = 1;         ///< seeds the start tours of restarts 1..
  int neighbours = 10;            ///< size of the neighbour lists (k nearest by distance)
  bool or_opt = true;             ///< Or-opt moves (segments of 1..max_segment_length) after 2-opt
  int max_segment_length = 3;
  /// Nearest-neighbour start tours go by straight-line distance whatever the search's cost (for
  /// collision-free path lengths that is what keeps them cheap).
  StartTour start = StartTour::NearestNeighbour;

  /// Throws ConfigError naming the bad field.
  void check() const;
};

struct LocalSearchResult {
  Tour tour;                          ///< best tour, starting with 0
  double cost = 0.0;
  int restarts_run = 0;               ///< fewer than requested when terminated early
  std::vector<double> restart_costs;  ///< final cost of each restart, in order
  std::uint64_t two_opt_moves = 0;    ///< improving moves applied (all restarts)
  std::uint64_t or_opt_moves = 0;
  bool terminated = false;            ///< stopped by the termination condition
};

/// For every node, the indices of its `k` nearest other nodes, nearest first (ties by index).
std::vector<std::vector<std::uint32_t>> nearest_neighbour_lists(const std::vector<Vec3d>& nodes, int k);

/// Greedy nearest-neighbour tour from `first` by straight-line distance, the nearest unvisited
/// node next (ties by index), rotated so that it starts with 0.
Tour nearest_neighbour_tour(const std::vector<Vec3d>& nodes, std::uint32_t first = 0);

/// Sum of the leg costs of the closed tour.
double tour_cost(const Tour& tour, const CostFunction& cost);

/// True if `tour` visits every node 0..num_nodes-1 exactly once and starts with 0.
bool is_valid_tour(const Tour& tour, std::size_t num_nodes);

/// Applies improving 2-opt moves until none is found (or `termination` stops it); returns the
/// number of moves applied. Never increases the cost.
std::uint64_t two_opt(Tour& tour, const CostFunction& cost, const std::vector<Vec3d>& nodes,
                      const std::vector<std::vector<std::uint32_t>>& neighbours,
                      const Termination& termination = {});

/// Applies improving Or-opt moves (a segment of 1..max_segment_length consecutive nodes moved,
/// possibly reversed, between two other neighbouring nodes) until none is found; returns the
/// number of moves. Never increases the cost.
std::uint64_t or_opt(Tour& tour, const CostFunction& cost, const std::vector<Vec3d>& nodes,
                     const std::vector<std::vector<std::uint32_t>>& neighbours, int max_segment_length = 3,
                     const Termination& termination = {});

/// The full local search: for each restart a start tour, then 2-opt and Or-opt alternately until
/// neither improves. `nodes[0]` is the depot. Deterministic for a given seed.
LocalSearchResult improve_tour(const std::vector<Vec3d>& nodes, const CostFunction& cost,
                               const LocalSearchOptions& options, const Termination& termination = {});

/// The straight-line cost function over `nodes`.
CostFunction euclidean_cost(const std::vector<Vec3d>& nodes);

}  // namespace reconplan::tsp
