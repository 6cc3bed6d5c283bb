// The k-d tree behind the neighbour lists and start tours (core/reconplan/tour/node_tree.h) gives
// exactly the answers of comparing every node with every other, ties included: checked against
// exhaustive references written here, on random nodes, on lattices full of equal distances and
// on repeated positions.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "reconplan/tour/node_tree.h"
#include "reconplan/tour/two_opt.h"

namespace reconplan::tsp {
namespace {

std::vector<std::uint32_t> exhaustive_nearest(const std::vector<Vec3d>& nodes, std::uint32_t i, std::size_t k) {
  std::vector<std::pair<double, std::uint32_t>> all;
  for (std::uint32_t j = 0; j < nodes.size(); ++j) {
    if (j != i) all.emplace_back((nodes[i] - nodes[j]).squaredNorm(), j);
  }
  std::sort(all.begin(), all.end());
  std::vector<std::uint32_t> out;
  for (std::size_t m = 0; m < std::min(k, all.size()); ++m) out.push_back(all[m].second);
  return out;
}

Tour exhaustive_greedy_tour(const std::vector<Vec3d>& nodes, std::uint32_t first) {
  std::vector<char> visited(nodes.size(), 0);
  Tour tour = {first};
  visited[first] = 1;
  while (tour.size() < nodes.size()) {
    std::uint32_t best = 0;
    double best_d = INFINITY;
    for (std::uint32_t j = 0; j < nodes.size(); ++j) {
      const double d = (nodes[tour.back()] - nodes[j]).norm();
      if (!visited[j] && d < best_d) best_d = d, best = j;  // ascending j: ties go to the smaller index
    }
    visited[best] = 1;
    tour.push_back(best);
  }
  std::rotate(tour.begin(), std::find(tour.begin(), tour.end(), 0u), tour.end());
  return tour;
}

std::vector<std::vector<Vec3d>> test_sets() {
  std::vector<std::vector<Vec3d>> sets;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> xy(0.0, 400.0), z(30.0, 60.0);
  std::vector<Vec3d> random(700);
  for (auto& p : random) p = Vec3d(xy(rng), xy(rng), z(rng));
  sets.push_back(random);
  // A 12 x 12 x 2 lattice at UTM-sized coordinates: every node has many neighbours at exactly the
  // same distance, so the order rests on the tie rule.
  std::vector<Vec3d> lattice;
  for (int a = 0; a < 12; ++a)
    for (int b = 0; b < 12; ++b)
      for (int c = 0; c < 2; ++c) lattice.emplace_back(500000.0 + 10.0 * a, 5000000.0 + 10.0 * b, 40.0 + 10.0 * c);
  sets.push_back(lattice);
  // Repeated positions (views at one place, home on top of a view).
  std::vector<Vec3d> repeated;
  for (int m = 0; m < 90; ++m) repeated.push_back(random[static_cast<std::size_t>(m % 23)]);
  sets.push_back(repeated);
  sets.push_back({Vec3d(1, 2, 3)});
  sets.push_back({Vec3d(1, 2, 3), Vec3d(1, 2, 3)});
  sets.push_back({Vec3d(0, 0, 0), Vec3d(5, 0, 0), Vec3d(-5, 0, 0)});
  return sets;
}

TEST(NodeTree, NearestNodesAreThoseOfTheExhaustiveSort) {
  for (const auto& nodes : test_sets()) {
    const NodeTree tree(nodes);
    for (std::size_t k : {std::size_t(1), std::size_t(10), std::size_t(33), nodes.size() + 5}) {
      for (std::uint32_t i = 0; i < nodes.size(); ++i) {
        ASSERT_EQ(tree.nearest(i, k), exhaustive_nearest(nodes, i, k)) << nodes.size() << " nodes, k " << k << ", node " << i;
      }
    }
    const auto lists = nearest_neighbour_lists(nodes, 10);
    for (std::uint32_t i = 0; i < nodes.size(); ++i) EXPECT_EQ(lists[i], exhaustive_nearest(nodes, i, 10));
  }
}

TEST(NodeTree, StartToursAreThoseOfTheExhaustiveGreedySearch) {
  for (const auto& nodes : test_sets()) {
    for (std::uint32_t first : {0u, static_cast<std::uint32_t>(nodes.size() / 2), static_cast<std::uint32_t>(nodes.size() - 1)}) {
      const Tour tour = nearest_neighbour_tour(nodes, first);
      ASSERT_TRUE(is_valid_tour(tour, nodes.size()));
      EXPECT_EQ(tour, exhaustive_greedy_tour(nodes, first)) << nodes.size() << " nodes from " << first;
    }
  }
}

TEST(NodeTree, RemovedNodesAreNoLongerNearest) {
  const std::vector<Vec3d> nodes = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(2, 0, 0), Vec3d(10, 0, 0)};
  NodeTree tree(nodes);
  EXPECT_EQ(tree.nearest_present(0), 1u);
  tree.remove(1);
  EXPECT_EQ(tree.nearest_present(0), 2u);
  tree.remove(2);
  tree.remove(2);  // twice is harmless
  EXPECT_EQ(tree.nearest_present(0), 3u);
  tree.remove(3);
  EXPECT_FALSE(tree.nearest_present(0).has_value());
  EXPECT_EQ(tree.nearest(0, 2), (std::vector<std::uint32_t>{1, 2}));  // removal concerns start tours only
}

}  // namespace
}  // namespace reconplan::tsp
