#include "reconplan/tour/tour_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "reconplan/util/error.h"

namespace reconplan::tsp {

Tour optimal_tour(std::size_t num_nodes, const CostFunction& cost) {
  if (num_nodes > kMaxExactNodes) {
    throw InputError("optimal_tour: " + std::to_string(num_nodes) + " nodes is too many for the exact solver (at most " +
                     std::to_string(kMaxExactNodes) + ")");
  }
  if (num_nodes <= 3) {
    Tour tour(num_nodes);
    for (std::size_t i = 0; i < num_nodes; ++i) tour[i] = static_cast<std::uint32_t>(i);
    return tour;
  }
  // best[mask][j]: shortest path from node 0 through the stops in `mask` (bits for nodes 1..n-1),
  // ending at node j (in mask).
  const std::size_t m = num_nodes - 1;
  const std::size_t subsets = std::size_t{1} << m;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(subsets * m, inf);
  std::vector<std::uint8_t> parent(subsets * m, 0xff);
  for (std::size_t j = 0; j < m; ++j) best[(std::size_t{1} << j) * m + j] = cost(0, static_cast<std::uint32_t>(j + 1));
  for (std::size_t mask = 1; mask < subsets; ++mask) {
    for (std::size_t j = 0; j < m; ++j) {
      const double here = best[mask * m + j];
      if (!(mask >> j & 1u) || here == inf) continue;
      for (std::size_t k = 0; k < m; ++k) {
        if (mask >> k & 1u) continue;
        const std::size_t next = mask | (std::size_t{1} << k);
        const double c = here + cost(static_cast<std::uint32_t>(j + 1), static_cast<std::uint32_t>(k + 1));
        if (c < best[next * m + k]) {
          best[next * m + k] = c;
          parent[next * m + k] = static_cast<std::uint8_t>(j);
        }
      }
    }
  }
  const std::size_t full = subsets - 1;
  double best_total = inf;
  std::size_t last = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const double c = best[full * m + j] + cost(static_cast<std::uint32_t>(j + 1), 0);
    if (c < best_total) {
      best_total = c;
      last = j;
    }
  }
  Tour reversed_path;
  std::size_t mask = full, j = last;
  while (true) {
    reversed_path.push_back(static_cast<std::uint32_t>(j + 1));
    const std::uint8_t p = parent[mask * m + j];
    mask &= ~(std::size_t{1} << j);
    if (p == 0xff) break;
    j = p;
  }
  Tour tour{0};
  tour.insert(tour.end(), reversed_path.rbegin(), reversed_path.rend());
  return tour;
}

namespace {

// Prim's algorithm on the complete graph over nodes 1..n-1 with penalised costs
// d(i,j) + pi[i] + pi[j]; returns the tree weight and the degree of each node in the tree.
double penalised_mst(const std::vector<Vec3d>& nodes, const std::vector<double>& pi, std::size_t skip,
                     std::vector<int>& degree) {
  const std::size_t n = nodes.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> key(n, inf);
  std::vector<std::size_t> from(n, n);
  std::vector<char> in_tree(n, 0);
  std::fill(degree.begin(), degree.end(), 0);
  std::size_t start = skip == 0 ? 1 : 0;
  key[start] = 0.0;
  double total = 0.0;
  for (std::size_t step = 0; step + 1 < n; ++step) {
    std::size_t u = n;
    double best = inf;
    for (std::size_t v = 0; v < n; ++v) {
      if (v != skip && !in_tree[v] && key[v] < best) {
        best = key[v];
        u = v;
      }
    }
    if (u == n) break;
    in_tree[u] = 1;
    total += best;
    if (from[u] != n) {
      ++degree[u];
      ++degree[from[u]];
    }
    for (std::size_t v = 0; v < n; ++v) {
      if (v == skip || in_tree[v]) continue;
      const double w = (nodes[u] - nodes[v]).norm() + pi[u] + pi[v];
      if (w < key[v]) {
        key[v] = w;
        from[v] = u;
      }
    }
  }
  return total;
}

}  // namespace

double minimum_spanning_tree_length(const std::vector<Vec3d>& nodes) {
  if (nodes.size() < 2) return 0.0;
  std::vector<double> pi(nodes.size(), 0.0);
  std::vector<int> degree(nodes.size());
  return penalised_mst(nodes, pi, nodes.size(), degree);
}

double one_tree_lower_bound(const std::vector<Vec3d>& nodes, int iterations) {
  const std::size_t n = nodes.size();
  if (n < 2) return 0.0;
  if (n == 2) return 2.0 * (nodes[0] - nodes[1]).norm();
  std::vector<double> pi(n, 0.0);
  std::vector<int> degree(n);
  double best_bound = 0.0;
  // Step size from the initial bound (Held, Wolfe & Crowder); halved when no progress is made.
  double step = 0.0;
  int since_improvement = 0;
  for (int it = 0; it < std::max(iterations, 1); ++it) {
    const double tree = penalised_mst(nodes, pi, 0, degree);
    // Connect the special node 0 with its two cheapest penalised edges.
    double first = std::numeric_limits<double>::infinity(), second = first;
    std::size_t first_node = 0, second_node = 0;
    for (std::size_t v = 1; v < n; ++v) {
      const double w = (nodes[0] - nodes[v]).norm() + pi[0] + pi[v];
      if (w < first) {
        second = first;
        second_node = first_node;
        first = w;
        first_node = v;
      } else if (w < second) {
        second = w;
        second_node = v;
      }
    }
    degree[0] = 2;
    ++degree[first_node];
    ++degree[second_node];
    double pi_sum = 0.0;
    for (double p : pi) pi_sum += p;
    const double bound = tree + first + second - 2.0 * pi_sum;
    if (bound > best_bound + 1e-9) {
      best_bound = bound;
      since_improvement = 0;
    } else if (++since_improvement >= 5) {
      step *= 0.5;
      since_improvement = 0;
    }
    double norm2 = 0.0;
    for (std::size_t v = 0; v < n; ++v) norm2 += double(degree[v] - 2) * double(degree[v] - 2);
    if (norm2 == 0.0) break;  // the 1-tree is a tour: the bound is the optimum
    if (it == 0) step = 0.01 * bound / std::sqrt(norm2);
    if (step < 1e-9 * bound) break;
    for (std::size_t v = 0; v < n; ++v) pi[v] += step * (degree[v] - 2);
  }
  return best_bound;
}

}  // namespace reconplan::tsp
