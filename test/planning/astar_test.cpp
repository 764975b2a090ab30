#include "p3dx/planning/astar.hpp"

#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/planning/quadtree.hpp"
#include "test_maps.hpp"

namespace p3dx::planning {
namespace {

// Reference: Dijkstra's shortest-path costs from `start` to every node.
std::vector<double> dijkstra(const GeometricGraph& g, int start) {
  std::vector<double> d(static_cast<std::size_t>(g.nodeCount()),
                        std::numeric_limits<double>::infinity());
  using E = std::pair<double, int>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> q;
  d[static_cast<std::size_t>(start)] = 0;
  q.emplace(0.0, start);
  while (!q.empty()) {
    const auto [du, u] = q.top();
    q.pop();
    if (du > d[static_cast<std::size_t>(u)]) continue;
    for (int k = g.offsets[static_cast<std::size_t>(u)];
         k < g.offsets[static_cast<std::size_t>(u) + 1]; ++k) {
      const int v = g.targets[static_cast<std::size_t>(k)];
      const double dv =
          du + (g.position[static_cast<std::size_t>(v)] - g.position[static_cast<std::size_t>(u)])
                   .norm();
      if (dv < d[static_cast<std::size_t>(v)]) {
        d[static_cast<std::size_t>(v)] = dv;
        q.emplace(dv, v);
      }
    }
  }
  return d;
}

bool isEdge(const GeometricGraph& g, int u, int v) {
  for (int k = g.offsets[static_cast<std::size_t>(u)];
       k < g.offsets[static_cast<std::size_t>(u) + 1]; ++k)
    if (g.targets[static_cast<std::size_t>(k)] == v) return true;
  return false;
}

TEST(AStar, MatchesDijkstraOnRandomQuadtreeGraphs) {
  int compared = 0;
  int unreachable = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    const int w = 60 + static_cast<int>(seed) * 7;
    const int h = 50 + static_cast<int>(seed) * 3;
    const std::vector<std::uint8_t> mask = test::randomMask(w, h, 14, 0.01, rng);
    const Quadtree qt(mask, w, h, 1 + static_cast<int>(seed % 4));
    const GeometricGraph& g = qt.graph();
    std::vector<int> free_leaves;
    for (int i = 0; i < qt.leafCount(); ++i)
      if (qt.leaves()[static_cast<std::size_t>(i)].free) free_leaves.push_back(i);
    if (free_leaves.size() < 2) continue;
    std::uniform_int_distribution<std::size_t> pick(0, free_leaves.size() - 1);
    for (int trial = 0; trial < 10; ++trial) {
      const int s = free_leaves[pick(rng)];
      const int t = free_leaves[pick(rng)];
      const std::vector<double> ref = dijkstra(g, s);
      const AStarResult a = aStar(g, s, t);
      const double expected = ref[static_cast<std::size_t>(t)];
      if (std::isinf(expected)) {
        EXPECT_FALSE(a.found);
        EXPECT_TRUE(a.nodes.empty());
        ++unreachable;
        continue;
      }
      ASSERT_TRUE(a.found);
      EXPECT_NEAR(a.cost, expected, 1e-9 * (1 + expected));
      ASSERT_FALSE(a.nodes.empty());
      EXPECT_EQ(a.nodes.front(), s);
      EXPECT_EQ(a.nodes.back(), t);
      double sum = 0;
      for (std::size_t i = 1; i < a.nodes.size(); ++i) {
        ASSERT_TRUE(isEdge(g, a.nodes[i - 1], a.nodes[i]));
        sum += (g.position[static_cast<std::size_t>(a.nodes[i])] -
                g.position[static_cast<std::size_t>(a.nodes[i - 1])])
                   .norm();
      }
      EXPECT_NEAR(sum, a.cost, 1e-9 * (1 + sum));
      ++compared;
    }
  }
  EXPECT_GT(compared, 50);
  EXPECT_GT(unreachable + compared, 100);
}

TEST(AStar, NoPathWhenDisconnected) {
  // A full blocked column splits the map in two.
  const int w = 64, h = 40;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 1);
  for (int r = 0; r < h; ++r) mask[static_cast<std::size_t>(r) * w + 31] = 0;
  const Quadtree qt(mask, w, h, 2);
  const AStarResult a = aStar(qt.graph(), qt.leafAt(2, 2), qt.leafAt(60, 30));
  EXPECT_FALSE(a.found);
  EXPECT_TRUE(a.nodes.empty());
  // Same side: found.
  EXPECT_TRUE(aStar(qt.graph(), qt.leafAt(2, 2), qt.leafAt(20, 38)).found);
}

TEST(AStar, SmallGraphPrefersTheShorterDetour) {
  // 0 -> 3 either via 1 (long) or via 2 (short).
  GeometricGraph g;
  g.position = {{0, 0}, {5, 5}, {5, -1}, {10, 0}};
  g.offsets = {0, 2, 4, 6, 8};
  g.targets = {1, 2, 0, 3, 0, 3, 1, 2};
  const AStarResult a = aStar(g, 0, 3);
  ASSERT_TRUE(a.found);
  EXPECT_EQ(a.nodes, (std::vector<int>{0, 2, 3}));
  EXPECT_NEAR(a.cost, 2 * std::hypot(5.0, 1.0), 1e-12);
  const AStarResult same = aStar(g, 1, 1);
  EXPECT_TRUE(same.found);
  EXPECT_EQ(same.nodes, std::vector<int>{1});
  EXPECT_EQ(same.cost, 0.0);
  EXPECT_THROW(aStar(g, 0, 4), std::out_of_range);
  EXPECT_THROW(aStar(g, -1, 0), std::out_of_range);
}

}  // namespace
}  // namespace p3dx::planning
