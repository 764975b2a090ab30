#pragma once
/// @file
/// A* search (Hart, Nilsson and Raphael 1968) over a graph embedded in the plane: the cost of
/// an edge is the Euclidean distance between its end nodes, the heuristic the Euclidean
/// distance to the goal (admissible and consistent, so the result is optimal).

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace p3dx::planning {

/// A directed graph in compressed-row form with a position per node. Node i's successors are
/// targets[offsets[i] .. offsets[i + 1]). Invariant: offsets.size() == position.size() + 1.
struct GeometricGraph {
  std::vector<Eigen::Vector2d> position;
  std::vector<int> offsets{0};
  std::vector<int> targets;

  int nodeCount() const { return static_cast<int>(position.size()); }
};

/// Result of aStar.
struct AStarResult {
  bool found = false;
  double cost = 0.0;       ///< sum of edge lengths along `nodes` (graph position units)
  std::vector<int> nodes;  ///< start ... goal; empty when not found
  int expanded = 0;        ///< nodes taken off the open list (a measure of work)
  /// lazyThetaStar only: per node of `nodes` (from the second), 1 when the step from the node
  /// before was taken in line of sight (not necessarily along an edge), 0 along an edge.
  std::vector<char> in_sight;
};

/// Shortest path from `start` to `goal` (node indices). Pure; O((V + E) log V).
/// @throws std::out_of_range when start or goal is not a node.
AStarResult aStar(const GeometricGraph& graph, int start, int goal);

/// Throws std::out_of_range "<who>: bad start node N" (or goal) when either is not a node of
/// @p graph.
void checkEndpoints(const GeometricGraph& graph, int start, int goal, const char* who);

namespace detail {
/// lazyThetaStar's state of a node, one record (a cache line holds four): the search touches
/// all of it at once, in an order that jumps across the graph.
struct SearchNode {
  double g;
  int parent;
  bool closed;
  bool sight;  ///< parent taken in line of sight
};
}  // namespace detail

/// Any-angle A* (Lazy Theta*: Nash, Koenig and Tovey, "Lazy Theta*: Any-Angle Path Planning
/// and Path Length Analysis in 3D", AAAI 2010) over the same graph: a node reached from u may
/// take u's parent as its own when the two are at most `max_sight` apart (graph position
/// units) and `visible(parent, node)` says the straight segment between their positions is
/// clear, checked once, when the node is expanded (else the best expanded neighbour along an
/// edge). Path costs are then those of taut paths rather than of node-to-node zigzags, so the
/// route chosen is the shortest after shortening far more often; not optimal in general.
/// `in_sight` tells which steps of the result were taken in sight.
/// @throws std::out_of_range when start or goal is not a node.
template <typename Visible>
AStarResult lazyThetaStar(const GeometricGraph& graph, int start, int goal, Visible&& visible,
                          double max_sight) {
  checkEndpoints(graph, start, goal, "lazyThetaStar");
  const int n = graph.nodeCount();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto at = [](auto& v, int i) -> auto& {
    return v[static_cast<std::size_t>(i)];
  };
  const Eigen::Vector2d& p_goal = at(graph.position, goal);
  using Node = detail::SearchNode;
  std::vector<Node> node(static_cast<std::size_t>(n), Node{kInf, -1, false, false});
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  auto dist = [&](int a, int b) { return (at(graph.position, a) - at(graph.position, b)).norm(); };

  AStarResult result;
  at(node, start).g = 0.0;
  at(node, start).parent = start;
  open.emplace((at(graph.position, start) - p_goal).norm(), start);
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    Node& nu = at(node, u);
    if (nu.closed) continue;
    nu.closed = true;
    ++result.expanded;
    // The parent was assumed in sight when u was reached; if it is not, the best closed
    // neighbour along an edge.
    const int pu = nu.parent;
    if (nu.sight && !visible(pu, u)) {
      nu.sight = false;
      nu.g = kInf;
      for (int k = at(graph.offsets, u); k < at(graph.offsets, u + 1); ++k) {
        const int v = at(graph.targets, k);
        const Node& nv = at(node, v);
        if (!nv.closed || v == u) continue;
        const double gv = nv.g + dist(v, u);
        if (gv < nu.g) {
          nu.g = gv;
          nu.parent = v;
        }
      }
    }
    if (u == goal) break;
    const int from = nu.parent;
    const double g_from = at(node, from).g;
    for (int k = at(graph.offsets, u); k < at(graph.offsets, u + 1); ++k) {
      const int v = at(graph.targets, k);
      Node& nv = at(node, v);
      if (nv.closed) continue;
      // Through u's parent (line of sight checked when v is expanded) unless u is the start.
      const bool via = from != u && dist(from, v) <= max_sight;
      const double gv = via ? g_from + dist(from, v) : nu.g + dist(u, v);
      if (gv < nv.g) {
        nv.g = gv;
        nv.parent = via ? from : u;
        nv.sight = via;
        open.emplace(gv + (at(graph.position, v) - p_goal).norm(), v);
      }
    }
  }
  if (!at(node, goal).closed) return result;
  result.found = true;
  result.cost = at(node, goal).g;
  for (int v = goal;; v = at(node, v).parent) {
    result.nodes.push_back(v);
    result.in_sight.push_back(at(node, v).sight ? 1 : 0);
    if (v == start) break;
  }
  std::reverse(result.nodes.begin(), result.nodes.end());
  std::reverse(result.in_sight.begin(), result.in_sight.end());
  result.in_sight.erase(result.in_sight.begin());  // the start's
  return result;
}

}  // namespace p3dx::planning
