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

// Calls fn(graph, s, t) for 10 random pairs of free leaves of a random quadtree per seed
// 1..seeds (sizes, blocks and minimum cells varying with the seed).
template <typename Fn>
void forRandomLeafPairs(unsigned seeds, Fn&& fn) {
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    std::mt19937 rng(seed);
    const int w = 60 + static_cast<int>(seed) * 7;
    const int h = 50 + static_cast<int>(seed) * 3;
    const std::vector<std::uint8_t> mask = test::randomMask(w, h, 14, 0.01, rng);
    const Quadtree qt(mask, w, h, 1 + static_cast<int>(seed % 4));
    std::vector<int> free_leaves;
    for (int i = 0; i < qt.leafCount(); ++i)
      if (qt.leaves()[static_cast<std::size_t>(i)].free) free_leaves.push_back(i);
    if (free_leaves.size() < 2) continue;
    std::uniform_int_distribution<std::size_t> pick(0, free_leaves.size() - 1);
    for (int trial = 0; trial < 10; ++trial) {
      const int s = free_leaves[pick(rng)];
      const int t = free_leaves[pick(rng)];
      fn(qt.graph(), s, t);
    }
  }
}

TEST(AStar, MatchesDijkstraOnRandomQuadtreeGraphs) {
  int compared = 0;
  int unreachable = 0;
  forRandomLeafPairs(12, [&](const GeometricGraph& g, int s, int t) {
    const std::vector<double> ref = dijkstra(g, s);
    const AStarResult a = aStar(g, s, t);
    const double expected = ref[static_cast<std::size_t>(t)];
    if (std::isinf(expected)) {
      EXPECT_FALSE(a.found);
      EXPECT_TRUE(a.nodes.empty());
      ++unreachable;
      return;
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
  });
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

// Lazy Theta* on the same random graphs: with every segment in sight it goes straight, with
// none it keeps to the edges and is never shorter than the shortest path along them.
TEST(LazyThetaStar, StraightWhenAllIsInSightAlongEdgesWhenNothingIs) {
  int compared = 0;
  forRandomLeafPairs(8, [&](const GeometricGraph& g, int s, int t) {
    const double ref = dijkstra(g, s)[static_cast<std::size_t>(t)];
    const auto all = [](int, int) { return true; };
    const auto none = [](int, int) { return false; };
    const AStarResult straight = lazyThetaStar(g, s, t, all, 1e9);
    const AStarResult edges = lazyThetaStar(g, s, t, none, 1e9);
    if (std::isinf(ref)) {
      EXPECT_FALSE(straight.found);
      EXPECT_FALSE(edges.found);
      return;
    }
    ASSERT_TRUE(straight.found);
    ASSERT_TRUE(edges.found);
    const Eigen::Vector2d ps = g.position[static_cast<std::size_t>(s)];
    const Eigen::Vector2d pt = g.position[static_cast<std::size_t>(t)];
    EXPECT_NEAR(straight.cost, (pt - ps).norm(), 1e-9 * (1 + ref));
    EXPECT_EQ(straight.nodes.front(), s);
    EXPECT_EQ(straight.nodes.back(), t);
    ASSERT_EQ(edges.in_sight.size() + 1, edges.nodes.size());
    double sum = 0;
    for (std::size_t i = 1; i < edges.nodes.size(); ++i) {
      ASSERT_TRUE(isEdge(g, edges.nodes[i - 1], edges.nodes[i]));
      EXPECT_EQ(edges.in_sight[i - 1], 0);
      sum += (g.position[static_cast<std::size_t>(edges.nodes[i])] -
              g.position[static_cast<std::size_t>(edges.nodes[i - 1])])
                 .norm();
    }
    EXPECT_NEAR(sum, edges.cost, 1e-9 * (1 + sum));
    EXPECT_GE(edges.cost, ref - 1e-9 * (1 + ref));
    ++compared;
  });
  EXPECT_GT(compared, 30);
}

TEST(LazyThetaStar, SightIsLimitedToMaxSight) {
  // A path graph 0 - 1 - 2 - 3 along x, 1 apart: with sight up to 1.5 every step is an edge.
  GeometricGraph g;
  g.position = {{0, 0}, {1, 0.5}, {2, 0}, {3, 0.5}};
  g.offsets = {0, 1, 3, 5, 6};
  g.targets = {1, 0, 2, 1, 3, 2};
  const auto all = [](int, int) { return true; };
  const AStarResult far = lazyThetaStar(g, 0, 3, all, 10.0);
  EXPECT_EQ(far.nodes, (std::vector<int>{0, 3}));
  const AStarResult near = lazyThetaStar(g, 0, 3, all, 1.5);
  EXPECT_EQ(near.nodes, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_THROW(lazyThetaStar(g, 0, 4, all, 1.0), std::out_of_range);
}

}  // namespace
}  // namespace p3dx::planning
