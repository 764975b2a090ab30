#include "grid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace p3dx::planning::bench {

GridPath gridAStar(const std::vector<std::uint8_t>& mask, int width, int height,
                   Eigen::Vector2i start, Eigen::Vector2i goal) {
  GridPath out;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  auto idx = [width](int c, int r) { return static_cast<std::size_t>(r) * width + c; };
  if (!mask[idx(start.x(), start.y())] || !mask[idx(goal.x(), goal.y())]) return out;
  constexpr float kSqrt2 = 1.41421356f;
  auto h = [&](int c, int r) {
    const float dx = static_cast<float>(std::abs(c - goal.x()));
    const float dy = static_cast<float>(std::abs(r - goal.y()));
    return std::max(dx, dy) + (kSqrt2 - 1.0f) * std::min(dx, dy);
  };
  std::vector<float> g(n, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  using Entry = std::pair<float, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const std::size_t s = idx(start.x(), start.y());
  const std::size_t t = idx(goal.x(), goal.y());
  g[s] = 0;
  open.emplace(h(start.x(), start.y()), static_cast<std::int32_t>(s));
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const std::size_t u = static_cast<std::size_t>(open.top().second);
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    ++out.expanded;
    if (u == t) break;
    const int uc = static_cast<int>(u % width);
    const int ur = static_cast<int>(u / width);
    for (int k = 0; k < 8; ++k) {
      const int vc = uc + kDc[k];
      const int vr = ur + kDr[k];
      if (vc < 0 || vr < 0 || vc >= width || vr >= height) continue;
      const std::size_t v = idx(vc, vr);
      if (!mask[v] || closed[v]) continue;
      if (k >= 4 && (!mask[idx(vc, ur)] || !mask[idx(uc, vr)])) continue;  // no corner cutting
      const float gv = g[u] + (k >= 4 ? kSqrt2 : 1.0f);
      if (gv < g[v]) {
        g[v] = gv;
        parent[v] = static_cast<std::int32_t>(u);
        open.emplace(gv + h(vc, vr), static_cast<std::int32_t>(v));
      }
    }
  }
  if (!closed[t]) return out;
  out.found = true;
  out.cost = g[t];
  for (std::int32_t v = static_cast<std::int32_t>(t); v != -1;
       v = parent[static_cast<std::size_t>(v)]) {
    out.cells.emplace_back(v % width, v / width);
  }
  std::reverse(out.cells.begin(), out.cells.end());
  return out;
}

std::vector<Eigen::Vector2i> turningPoints(const std::vector<Eigen::Vector2i>& cells) {
  if (cells.size() <= 2) return cells;
  std::vector<Eigen::Vector2i> out{cells.front()};
  for (std::size_t i = 1; i + 1 < cells.size(); ++i) {
    if (cells[i] - cells[i - 1] != cells[i + 1] - cells[i]) out.push_back(cells[i]);
  }
  out.push_back(cells.back());
  return out;
}

}  // namespace p3dx::planning::bench
