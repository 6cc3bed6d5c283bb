#pragma once
// Reference values for judging tours: the optimum of small instances (Held-Karp dynamic
// programming) and a lower bound for large ones (the Held-Karp 1-tree bound with subgradient
// ascent). Both work on straight-line distances; since every collision-free leg is at least as
// long as the straight line, the bound also holds for tours over path-length costs.
#include <cstdint>
#include <vector>

#include "reconplan/geometry/types.h"
#include "reconplan/tour/two_opt.h"

namespace reconplan::tsp {

/// The optimal closed tour through all nodes (node 0 first) by dynamic programming over subsets.
/// Throws InputError for more than kMaxExactNodes nodes (time and memory grow as 2^n · n²).
inline constexpr std::size_t kMaxExactNodes = 16;
Tour optimal_tour(std::size_t num_nodes, const CostFunction& cost);

/// Lower bound on the length of any closed tour through `nodes` (straight-line distances):
/// the best 1-tree bound found by `iterations` steps of subgradient ascent (Held & Karp 1971).
/// O(iterations · n²) time, O(n) memory.
double one_tree_lower_bound(const std::vector<Vec3d>& nodes, int iterations = 100);

/// Length of a minimum spanning tree over `nodes` (a weaker, simpler bound).
double minimum_spanning_tree_length(const std::vector<Vec3d>& nodes);

}  // namespace reconplan::tsp
