#include "p3dx/avoidance/give_way.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace p3dx::avoidance {

bool findPocket(const map::ConfigSpace& cspace, const geometry::Pose2& start,
                const std::vector<Eigen::Vector2d>& lane,
                const std::vector<Eigen::Vector2d>& obstacles, const PocketParams& params,
                Eigen::Vector2d& pocket) {
  const map::OccupancyGrid& grid = cspace.grid();
  const double res = grid.resolution();
  const Eigen::Vector2d from(start.x, start.y);
  int c0 = 0, r0 = 0;
  if (!grid.worldToCell(from, c0, r0) || !cspace.isFree(c0, r0)) return false;
  // A window round the start that holds every cell within `range`.
  const int half = static_cast<int>(std::ceil(params.range / res)) + 1;
  const int side = 2 * half + 1;
  const auto index = [&](int c, int r) { return (r - r0 + half) * side + (c - c0 + half); };
  const auto inside = [&](int c, int r) {
    return std::abs(c - c0) <= half && std::abs(r - r0) <= half && grid.inBounds(c, r);
  };
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(side) * side, 0);
  const int reach = static_cast<int>(std::ceil(params.obstacle_radius / res));
  for (const Eigen::Vector2d& p : obstacles) {
    if ((p - from).norm() <= params.obstacle_radius + res) continue;  // the robot is there
    int pc = 0, pr = 0;
    if (!grid.worldToCell(p, pc, pr)) continue;
    for (int r = pr - reach; r <= pr + reach; ++r) {
      for (int c = pc - reach; c <= pc + reach; ++c) {
        if (!inside(c, r)) continue;
        if ((grid.cellCenter(c, r) - p).norm() <= params.obstacle_radius) {
          blocked[static_cast<std::size_t>(index(c, r))] = 1;
        }
      }
    }
  }
  const Eigen::Vector2d heading(std::cos(start.theta), std::sin(start.theta));
  const auto pocketAt = [&](int c, int r) {
    if (cspace.clearance(c, r) < params.clearance) return false;
    const Eigen::Vector2d q = grid.cellCenter(c, r);
    if ((q - from).dot(heading) < -params.behind) return false;
    return std::all_of(lane.begin(), lane.end(), [&](const Eigen::Vector2d& l) {
      return (q - l).squaredNorm() >= params.offset * params.offset;
    });
  };
  // Dijkstra over the window's free cells, nearest first.
  std::vector<float> dist(static_cast<std::size_t>(side) * side,
                          std::numeric_limits<float>::infinity());
  using Item = std::pair<float, int>;  // (way there, window index)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[static_cast<std::size_t>(index(c0, r0))] = 0.0f;
  open.push({0.0f, index(c0, r0)});
  constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(i)]) continue;
    if (d > params.range) break;
    const int c = c0 - half + i % side;
    const int r = r0 - half + i / side;
    if (pocketAt(c, r)) {
      pocket = grid.cellCenter(c, r);
      return true;
    }
    for (int k = 0; k < 8; ++k) {
      const int nc = c + kDc[k];
      const int nr = r + kDr[k];
      if (!inside(nc, nr) || !cspace.isFree(nc, nr)) continue;
      const int j = index(nc, nr);
      if (blocked[static_cast<std::size_t>(j)] != 0) continue;
      if ((grid.cellCenter(nc, nr) - from).dot(heading) > params.ahead) continue;
      const float nd = d + static_cast<float>(res * (k < 4 ? 1.0 : std::sqrt(2.0)));
      if (nd < dist[static_cast<std::size_t>(j)]) {
        dist[static_cast<std::size_t>(j)] = nd;
        open.push({nd, j});
      }
    }
  }
  return false;
}

}  // namespace p3dx::avoidance
