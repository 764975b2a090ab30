#include "p3dx/planning/astar.hpp"

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace p3dx::planning {

void checkEndpoints(const GeometricGraph& graph, int start, int goal, const char* who) {
  const int n = graph.nodeCount();
  if (start < 0 || start >= n)
    throw std::out_of_range(std::string(who) + ": bad start node " + std::to_string(start));
  if (goal < 0 || goal >= n)
    throw std::out_of_range(std::string(who) + ": bad goal node " + std::to_string(goal));
}

AStarResult aStar(const GeometricGraph& graph, int start, int goal) {
  checkEndpoints(graph, start, goal, "aStar");
  const int n = graph.nodeCount();

  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d& p_goal = graph.position[static_cast<std::size_t>(goal)];
  std::vector<double> g(static_cast<std::size_t>(n), kInf);
  std::vector<int> parent(static_cast<std::size_t>(n), -1);
  std::vector<char> closed(static_cast<std::size_t>(n), 0);
  using Entry = std::pair<double, int>;  // (f, node); lazy deletion of stale entries
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;

  AStarResult result;
  g[static_cast<std::size_t>(start)] = 0.0;
  open.emplace((graph.position[static_cast<std::size_t>(start)] - p_goal).norm(), start);
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed[static_cast<std::size_t>(u)]) continue;
    closed[static_cast<std::size_t>(u)] = 1;
    ++result.expanded;
    if (u == goal) break;
    const Eigen::Vector2d& pu = graph.position[static_cast<std::size_t>(u)];
    const double gu = g[static_cast<std::size_t>(u)];
    for (int k = graph.offsets[static_cast<std::size_t>(u)];
         k < graph.offsets[static_cast<std::size_t>(u) + 1]; ++k) {
      const int v = graph.targets[static_cast<std::size_t>(k)];
      if (closed[static_cast<std::size_t>(v)]) continue;
      const Eigen::Vector2d& pv = graph.position[static_cast<std::size_t>(v)];
      const double gv = gu + (pv - pu).norm();
      if (gv < g[static_cast<std::size_t>(v)]) {
        g[static_cast<std::size_t>(v)] = gv;
        parent[static_cast<std::size_t>(v)] = u;
        open.emplace(gv + (pv - p_goal).norm(), v);
      }
    }
  }
  if (!closed[static_cast<std::size_t>(goal)]) return result;
  result.found = true;
  result.cost = g[static_cast<std::size_t>(goal)];
  for (int v = goal; v != -1; v = parent[static_cast<std::size_t>(v)]) result.nodes.push_back(v);
  std::reverse(result.nodes.begin(), result.nodes.end());
  return result;
}

}  // namespace p3dx::planning
