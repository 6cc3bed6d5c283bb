#include "reconplan/tour/two_opt.h"

#include <algorithm>
#include <deque>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include "reconplan/tour/node_tree.h"
#include "reconplan/util/error.h"

namespace reconplan::tsp {
namespace {

// Moves must gain more than this (relative to the leg lengths involved) so that rounding noise
// never makes the search cycle.
constexpr double kMinGain = 1e-9;

// Position bookkeeping for a cyclic tour stored as an array.
class CyclicTour {
 public:
  explicit CyclicTour(Tour& tour) : tour_(tour), pos_(tour.size()) {
    for (std::size_t i = 0; i < tour_.size(); ++i) pos_[tour_[i]] = static_cast<std::uint32_t>(i);
  }
  std::size_t size() const { return tour_.size(); }
  std::uint32_t next(std::uint32_t node) const { return tour_[(pos_[node] + 1) % size()]; }
  std::uint32_t prev(std::uint32_t node) const { return tour_[(pos_[node] + size() - 1) % size()]; }
  std::uint32_t pos(std::uint32_t node) const { return pos_[node]; }

  /// Reverses the path from `from` forward to `to`. The complement is reversed instead when it
  /// is shorter: the resulting cycle is the same (the cost is symmetric).
  void reverse_path(std::uint32_t from, std::uint32_t to) {
    const std::size_t n = size();
    std::size_t i = pos_[from], j = pos_[to];
    std::size_t length = (j + n - i) % n + 1;
    if (2 * length > n) {
      const std::size_t new_i = (j + 1) % n, new_j = (i + n - 1) % n;
      i = new_i;
      j = new_j;
      length = n - length;
    }
    for (std::size_t k = 0; k < length / 2; ++k) {
      const std::size_t a = (i + k) % n, b = (j + n - k) % n;
      std::swap(tour_[a], tour_[b]);
      pos_[tour_[a]] = static_cast<std::uint32_t>(a);
      pos_[tour_[b]] = static_cast<std::uint32_t>(b);
    }
  }

  /// The node at position k counted from the origin (see move_segment).
  std::uint32_t at(std::size_t k) const { return tour_[(origin_ + k) % size()]; }

  /// An Or-opt move: the segment seg_first..seg_last (forward) is taken out and inserted between
  /// `after` and its successor, reversed if asked. Only the segment and the shorter stretch of
  /// tour between its old and new place are rewritten (not the whole array: a district tour has
  /// 99,202 stops). The origin then moves to the node that followed the segment, so positions
  /// counted from it are those of the tour rebuilt from there, which is what Or-opt's sweep
  /// continues on.
  void move_segment(std::uint32_t seg_first, std::uint32_t seg_last, std::uint32_t after, bool reversed) {
    const std::size_t n = size();
    const std::size_t length = (pos_[seg_last] + n - pos_[seg_first]) % n + 1;
    std::vector<std::uint32_t> segment;
    segment.reserve(length);
    for (std::uint32_t v = seg_first;; v = next(v)) {
      segment.push_back(v);
      if (v == seg_last) break;
    }
    if (reversed) std::reverse(segment.begin(), segment.end());
    const std::uint32_t following = next(seg_last);
    const std::size_t ahead = (pos_[after] + n - pos_[following]) % n + 1;  // following .. after
    std::vector<std::uint32_t> block;
    std::size_t write;  // where the rewritten stretch starts
    if (ahead <= n - length - ahead) {
      // following .. after close the gap; the segment goes behind them.
      for (std::size_t k = 0; k < ahead; ++k) block.push_back(tour_[(pos_[following] + k) % n]);
      write = pos_[seg_first];
      block.insert(block.end(), segment.begin(), segment.end());
    } else {
      // The nodes from after's successor to the segment's predecessor move up behind it.
      const std::size_t behind = n - length - ahead;
      const std::size_t first = (pos_[after] + 1) % n;
      block = segment;
      for (std::size_t k = 0; k < behind; ++k) block.push_back(tour_[(first + k) % n]);
      write = first;
    }
    for (std::size_t k = 0; k < block.size(); ++k) {
      const std::size_t at_pos = (write + k) % n;
      tour_[at_pos] = block[k];
      pos_[block[k]] = static_cast<std::uint32_t>(at_pos);
    }
    origin_ = pos_[following];
  }

 private:
  Tour& tour_;
  std::vector<std::uint32_t> pos_;
  std::size_t origin_ = 0;
};

void rotate_to_depot(Tour& tour) {
  auto it = std::find(tour.begin(), tour.end(), 0u);
  std::rotate(tour.begin(), it, tour.end());
}

Tour random_tour(std::size_t num_nodes, std::mt19937_64& rng) {
  Tour tour(num_nodes);
  std::iota(tour.begin(), tour.end(), 0u);
  std::shuffle(tour.begin() + 1, tour.end(), rng);
  return tour;
}

}  // namespace

void LocalSearchOptions::check() const {
  if (restarts < 1) throw ConfigError("tour local search: restarts must be >= 1, got " + std::to_string(restarts));
  if (neighbours < 1)
    throw ConfigError("tour local search: neighbours must be >= 1, got " + std::to_string(neighbours));
  if (max_segment_length < 1)
    throw ConfigError("tour local search: max_segment_length must be >= 1, got " +
                      std::to_string(max_segment_length));
}

std::vector<std::vector<std::uint32_t>> nearest_neighbour_lists(const std::vector<Vec3d>& nodes, int k) {
  const NodeTree tree(nodes);
  std::vector<std::vector<std::uint32_t>> lists(nodes.size());
  const auto kk = static_cast<std::size_t>(std::max(k, 0));
  for (std::size_t i = 0; i < nodes.size(); ++i) lists[i] = tree.nearest(static_cast<std::uint32_t>(i), kk);
  return lists;
}

Tour nearest_neighbour_tour(const std::vector<Vec3d>& nodes, std::uint32_t first) {
  Tour tour;
  if (nodes.empty()) return tour;
  tour.reserve(nodes.size());
  NodeTree unvisited(nodes);
  std::uint32_t current = first;
  for (;;) {
    tour.push_back(current);
    unvisited.remove(current);
    const std::optional<std::uint32_t> next = unvisited.nearest_present(current);
    if (!next) break;
    current = *next;
  }
  rotate_to_depot(tour);
  return tour;
}

double tour_cost(const Tour& tour, const CostFunction& cost) {
  double total = 0.0;
  for (std::size_t i = 0; i < tour.size(); ++i) total += cost(tour[i], tour[(i + 1) % tour.size()]);
  return tour.size() < 2 ? 0.0 : total;
}

bool is_valid_tour(const Tour& tour, std::size_t num_nodes) {
  if (tour.size() != num_nodes || (num_nodes > 0 && tour[0] != 0)) return false;
  std::vector<char> seen(num_nodes, 0);
  for (std::uint32_t v : tour) {
    if (v >= num_nodes || seen[v]) return false;
    seen[v] = 1;
  }
  return true;
}

std::uint64_t two_opt(Tour& tour, const CostFunction& cost, const std::vector<Vec3d>& nodes,
                      const std::vector<std::vector<std::uint32_t>>& neighbours, const Termination& termination) {
  if (tour.size() < 4) return 0;
  CyclicTour cyc(tour);
  const std::size_t n = tour.size();
  // Don't-look bits: only nodes whose tour edges changed are examined again.
  std::deque<std::uint32_t> queue(tour.begin(), tour.end());
  std::vector<char> queued(n, 1);
  std::uint64_t moves = 0, examined = 0;
  std::uint64_t moves_at_last_sweep = 0;
  for (;;) {
    if (queue.empty()) {
      // A reversal flips the orientation of the nodes inside it without changing their legs, which
      // can enable moves at nodes whose bits are off; a full sweep without a move proves 2-optimality.
      if (moves == moves_at_last_sweep) break;
      moves_at_last_sweep = moves;
      for (std::uint32_t v : tour) {
        queued[v] = 1;
        queue.push_back(v);
      }
    }
    if ((++examined & 255u) == 0 && termination.should_stop()) break;
    const std::uint32_t a = queue.front();
    queue.pop_front();
    queued[a] = 0;
    bool improved = false;
    for (int direction = 0; direction < 2 && !improved; ++direction) {
      const bool forward = direction == 0;
      const std::uint32_t b = forward ? cyc.next(a) : cyc.prev(a);
      const double d_ab = cost(a, b);
      for (std::uint32_t c : neighbours[a]) {
        // Neighbours are sorted by distance, a lower bound of the cost: no later one can gain.
        if ((nodes[a] - nodes[c]).norm() >= d_ab) break;
        const double g1 = d_ab - cost(a, c);
        if (g1 <= kMinGain) continue;
        const std::uint32_t d = forward ? cyc.next(c) : cyc.prev(c);
        if (c == b || d == a) continue;
        const double gain = g1 + cost(c, d) - cost(b, d);
        if (gain <= kMinGain * (1.0 + d_ab)) continue;
        if (forward) {
          cyc.reverse_path(b, c);  // a b ... c d  ->  a c ... b d
        } else {
          cyc.reverse_path(a, d);  // b a ... d c  ->  b d ... a c
        }
        ++moves;
        improved = true;
        for (std::uint32_t v : {a, b, c, d}) {
          if (!queued[v]) {
            queued[v] = 1;
            queue.push_back(v);
          }
        }
        break;
      }
    }
  }
  rotate_to_depot(tour);
  return moves;
}

std::uint64_t or_opt(Tour& tour, const CostFunction& cost, const std::vector<Vec3d>& nodes,
                     const std::vector<std::vector<std::uint32_t>>& neighbours, int max_segment_length,
                     const Termination& termination) {
  std::uint64_t moves = 0;
  const std::size_t n = tour.size();
  CyclicTour cyc(tour);
  bool improved = true;
  while (improved && !termination.should_stop()) {
    improved = false;
    for (std::size_t start_pos = 0; start_pos < n; ++start_pos) {
      const std::uint32_t s1 = cyc.at(start_pos);
      for (int length = 1; length <= max_segment_length; ++length) {
        if (static_cast<std::size_t>(length) + 3 > n) break;
        std::uint32_t s2 = s1;
        for (int k = 1; k < length; ++k) s2 = cyc.next(s2);
        const std::uint32_t p = cyc.prev(s1), nx = cyc.next(s2);
        const double removal_gain = cost(p, s1) + cost(s2, nx) - cost(p, nx);
        if (removal_gain <= kMinGain) continue;
        auto in_segment = [&](std::uint32_t v) {
          return (cyc.pos(v) + n - cyc.pos(s1)) % n < static_cast<std::size_t>(length);
        };
        double best_gain = kMinGain * (1.0 + removal_gain);
        std::uint32_t best_after = 0;
        bool best_reversed = false, found = false;
        auto try_edge = [&](std::uint32_t c, std::uint32_t d) {
          if (in_segment(c) || in_segment(d)) return;
          const double edge = cost(c, d);
          const double forward_gain = removal_gain - (cost(c, s1) + cost(s2, d) - edge);
          const double reversed_gain = removal_gain - (cost(c, s2) + cost(s1, d) - edge);
          if (forward_gain > best_gain) {
            best_gain = forward_gain;
            best_after = c;
            best_reversed = false;
            found = true;
          }
          if (reversed_gain > best_gain) {
            best_gain = reversed_gain;
            best_after = c;
            best_reversed = true;
            found = true;
          }
        };
        // Positive partial gain (as in Lin-Kernighan): the new leg end-x must be shorter than the
        // removed leg at that end; neighbours are sorted by distance, a lower bound of the cost.
        const double limit = std::max(cost(p, s1), cost(s2, nx));
        for (std::uint32_t end : {s1, s2}) {
          for (std::uint32_t x : neighbours[end]) {
            if ((nodes[end] - nodes[x]).norm() >= limit) break;
            try_edge(x, cyc.next(x));
            try_edge(cyc.prev(x), x);
          }
        }
        if (found) {
          cyc.move_segment(s1, s2, best_after, best_reversed);
          ++moves;
          improved = true;
          break;
        }
      }
    }
  }
  rotate_to_depot(tour);
  return moves;
}

LocalSearchResult improve_tour(const std::vector<Vec3d>& nodes, const CostFunction& cost,
                               const LocalSearchOptions& options, const Termination& termination) {
  options.check();
  LocalSearchResult result;
  const std::size_t n = nodes.size();
  if (n == 0) return result;
  const auto neighbours = nearest_neighbour_lists(nodes, options.neighbours);
  std::mt19937_64 rng(options.seed);
  result.cost = std::numeric_limits<double>::infinity();
  for (int restart = 0; restart < options.restarts; ++restart) {
    if (restart > 0 && termination.should_stop()) {
      result.terminated = true;
      break;
    }
    Tour tour;
    if (restart == 0) {
      tour = nearest_neighbour_tour(nodes, 0);
    } else if (options.start == StartTour::NearestNeighbour) {
      tour = nearest_neighbour_tour(nodes, static_cast<std::uint32_t>(rng() % n));
    } else {
      tour = random_tour(n, rng);
    }
    for (;;) {
      result.two_opt_moves += two_opt(tour, cost, nodes, neighbours, termination);
      if (!options.or_opt || termination.should_stop()) break;
      const std::uint64_t moved = or_opt(tour, cost, nodes, neighbours, options.max_segment_length, termination);
      result.or_opt_moves += moved;
      if (moved == 0) break;
    }
    const double c = tour_cost(tour, cost);
    result.restart_costs.push_back(c);
    ++result.restarts_run;
    if (c < result.cost) {
      result.cost = c;
      result.tour = std::move(tour);
    }
  }
  if (termination.should_stop()) result.terminated = true;
  return result;
}

CostFunction euclidean_cost(const std::vector<Vec3d>& nodes) {
  return [&nodes](std::uint32_t i, std::uint32_t j) { return (nodes[i] - nodes[j]).norm(); };
}

}  // namespace reconplan::tsp
