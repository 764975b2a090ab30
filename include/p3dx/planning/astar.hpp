#pragma once
/// @file
/// A* search (Hart, Nilsson and Raphael 1968) over a graph embedded in the plane: the cost of
/// an edge is the Euclidean distance between its end nodes, the heuristic the Euclidean
/// distance to the goal (admissible and consistent, so the result is optimal).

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
};

/// Shortest path from `start` to `goal` (node indices). Pure; O((V + E) log V).
/// @throws std::out_of_range when start or goal is not a node.
AStarResult aStar(const GeometricGraph& graph, int start, int goal);

}  // namespace p3dx::planning
