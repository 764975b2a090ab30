#include "p3dx/control/nearest_point.hpp"

#include <algorithm>
#include <cmath>

namespace p3dx::control {

NearestPointResult nearestPoint(const NearestPointState& state,
                                const trajectory::Trajectory& trajectory,
                                const geometry::Pose2& pose, const NearestPointParams& params) {
  NearestPointResult out;
  if (trajectory.empty()) return out;
  const std::size_t n = trajectory.size();
  const std::size_t first = std::min(state.index, n - 1);
  const std::size_t last = std::min(n - 1, first + std::max<std::size_t>(params.window_samples, 1));
  const double s_end = trajectory[first].s + params.window_distance;
  std::size_t best = first;
  double best_d2 = std::hypot(trajectory[first].x - pose.x, trajectory[first].y - pose.y);
  best_d2 *= best_d2;
  for (std::size_t i = first + 1; i <= last; ++i) {
    const trajectory::Sample& q = trajectory[i];
    if (params.window_distance > 0.0 && q.s > s_end) break;
    const double dx = q.x - pose.x;
    const double dy = q.y - pose.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  out.state.index = best;
  out.distance = std::sqrt(best_d2);
  return out;
}

std::size_t timeIndex(const trajectory::Trajectory& trajectory, double t, std::size_t hint) {
  if (trajectory.empty()) return 0;
  const std::size_t n = trajectory.size();
  std::size_t i = std::min(hint, n - 1);
  if (trajectory[i].t > t) {
    // Went back in time: binary search for the last sample with t_k <= t.
    auto it =
        std::upper_bound(trajectory.begin(), trajectory.begin() + static_cast<long>(i) + 1, t,
                         [](double value, const trajectory::Sample& s) { return value < s.t; });
    return it == trajectory.begin() ? 0 : static_cast<std::size_t>(it - trajectory.begin()) - 1;
  }
  while (i + 1 < n && trajectory[i + 1].t <= t) ++i;
  return i;
}

}  // namespace p3dx::control
