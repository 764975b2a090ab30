#pragma once
// Drives a SimRobot through waypoints with a simple heading controller on the TRUE pose
// (10 Hz, like the daemon), to measure what odometry alone would have made of the lap.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/sim/sim_robot.hpp"

namespace p3dx::sim::testing {

// `x y` per line, `#` comments.
inline std::vector<Eigen::Vector2d> readWaypointFile(const std::string& path) {
  std::vector<Eigen::Vector2d> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    double x, y;
    if (ls >> x >> y) out.emplace_back(x, y);
  }
  return out;
}

// The initial pose: at the first waypoint, heading to the second.
inline geometry::Pose2 startPose(const std::vector<Eigen::Vector2d>& wp) {
  const Eigen::Vector2d d = wp[1] - wp[0];
  return {wp[0].x(), wp[0].y(), std::atan2(d.y(), d.x())};
}

// Returns the simulated duration; stops within 0.05 m of the last waypoint.
inline double driveLap(SimRobot& robot, const std::vector<Eigen::Vector2d>& wp, double cruise = 0.3,
                       double max_omega = 0.8, double max_time = 2000.0) {
  std::size_t target = 1;
  double t = robot.time();
  while (t < max_time) {
    const geometry::Pose2& p = robot.truePose();
    const Eigen::Vector2d to = wp[target] - Eigen::Vector2d(p.x, p.y);
    const bool last = target + 1 == wp.size();
    if (to.norm() < (last ? 0.05 : 0.3)) {
      if (last) break;
      ++target;
      continue;
    }
    const double e = geometry::wrapAngle(std::atan2(to.y(), to.x()) - p.theta);
    const double c = std::max(0.0, std::cos(e));
    double v = cruise * c * c * c;
    if (last) v = std::min(v, 0.5 * to.norm());
    const double omega = std::clamp(1.5 * e, -max_omega, max_omega);
    robot.setCommand({v, omega});
    t += 0.1;
    robot.advanceTo(t);
  }
  robot.setCommand({0.0, 0.0});
  robot.advanceTo(t + 2.0);
  return t;
}

}  // namespace p3dx::sim::testing
