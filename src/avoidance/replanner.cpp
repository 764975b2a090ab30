#include "p3dx/avoidance/replanner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>

namespace p3dx::avoidance {

std::vector<std::size_t> waypointSamples(const trajectory::Trajectory& reference,
                                         const std::vector<Eigen::Vector2d>& waypoints) {
  std::vector<std::size_t> out;
  out.reserve(waypoints.size());
  std::size_t from = 0;
  for (const auto& w : waypoints) {
    // The first sample at the waypoint (within a few centimetres) from the previous one on;
    // failing that, the nearest.
    std::size_t found = reference.size();
    double best = 1e300;
    std::size_t nearest = reference.size();
    for (std::size_t j = from; j < reference.size(); ++j) {
      const double d = std::hypot(reference[j].x - w.x(), reference[j].y - w.y());
      if (d < 0.05) {
        found = j;
        break;
      }
      if (d < best) {
        best = d;
        nearest = j;
      }
    }
    if (found == reference.size() && best < 0.5) found = nearest;
    out.push_back(found);
    if (found < reference.size()) from = found;
  }
  return out;
}

void prependTurn(trajectory::Trajectory& reference, double heading, double omega, double dt) {
  if (reference.empty() || !(omega > 0.0) || !(dt > 0.0)) return;
  const trajectory::Sample first = reference.front();
  const double turn = geometry::wrapAngle(first.theta - heading);
  if (std::abs(turn) < 0.05) return;
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(turn) / (omega * dt))));
  trajectory::Trajectory out;
  out.reserve(reference.size() + n);
  for (int k = 0; k < n; ++k) {
    trajectory::Sample s = first;
    s.t = first.t + k * dt;
    s.theta = geometry::wrapAngle(heading + turn * k / n);
    s.v = 0.0;
    s.omega = turn > 0 ? omega : -omega;
    s.curvature = 0.0;
    s.s = first.s;
    out.push_back(s);
  }
  const double shift = n * dt;
  for (trajectory::Sample s : reference) {
    s.t += shift;
    out.push_back(s);
  }
  reference = std::move(out);
}

Replanner::Replanner(map::OccupancyGrid grid, const map::ConfigSpaceParams& cspace,
                     const mission::MissionOptions& options)
    : grid_(std::move(grid)), cspace_(cspace), options_(options) {}

ReplanResult Replanner::plan(const ReplanRequest& req) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  ReplanResult out;
  auto where = [](const Eigen::Vector2d& p) {
    std::ostringstream os;
    os.precision(2);
    os << std::fixed << "(" << p.x() << ", " << p.y() << ")";
    return os.str();
  };
  try {
    const Eigen::Vector2d start(req.start.x, req.start.y);
    const double keep_clear = cspace_.robot_radius + cspace_.margin + 2.0 * grid_.resolution();
    const double res = grid_.resolution();
    const int reach = static_cast<int>(std::ceil(req.obstacle_radius / res));
    for (const auto& p : req.obstacles) {
      if ((p - start).norm() < keep_clear + req.obstacle_radius) continue;
      int c0, r0;
      if (!grid_.worldToCell(p, c0, r0)) continue;
      for (int r = r0 - reach; r <= r0 + reach; ++r) {
        for (int c = c0 - reach; c <= c0 + reach; ++c) {
          if (!grid_.inBounds(c, r)) continue;
          if ((grid_.cellCenter(c, r) - p).norm() <= req.obstacle_radius + 0.5 * res) {
            grid_.set(c, r, map::CellState::kOccupied);
          }
        }
      }
    }
    const map::ConfigSpace cspace(grid_, cspace_);
    if (!cspace.isFreeAt(start)) {
      out.error = "the robot at " + where(start) + " is not in free space";
      return out;
    }
    out.waypoints.push_back(start);
    for (std::size_t i = 0; i < req.waypoints.size(); ++i) {
      const bool last = i + 1 == req.waypoints.size();
      if (cspace.isFreeAt(req.waypoints[i])) {
        out.waypoints.push_back(req.waypoints[i]);
      } else if (last) {
        out.error = "the goal " + where(req.waypoints[i]) + " is blocked";
        return out;
      } else {
        ++out.dropped;
      }
    }
    if (out.waypoints.size() < 2) {
      out.error = "no waypoint left to plan to";
      return out;
    }
    mission::MissionResult plan = mission::planMission(cspace, out.waypoints, options_);
    if (!plan.ok) {
      out.error = "no way from " + where(start) + ": " + plan.error;
      return out;
    }
    out.reference = std::move(plan.trajectory);
    prependTurn(out.reference, req.start.theta, options_.max_omega, options_.dt);
    out.ok = out.reference.size() >= 2;
    if (!out.ok) out.error = "the new reference is too short";
  } catch (const std::exception& e) {
    out.ok = false;
    out.error = std::string("replanning failed: ") + e.what();
  }
  out.plan_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace p3dx::avoidance
