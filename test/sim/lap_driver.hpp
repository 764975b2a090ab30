#pragma once
// Drives a SimRobot through waypoints with the tests' waypoint follower on the TRUE pose
// (10 Hz, like the daemon), to measure what odometry alone would have made of the lap.

#include <vector>

#include <Eigen/Core>

#include "p3dx/sim/sim_robot.hpp"
#include "support/waypoint_follower.hpp"

namespace p3dx::sim::testing {

// Returns the simulated duration; stops within 0.05 m of the last waypoint.
inline double driveLap(SimRobot& robot, const std::vector<Eigen::Vector2d>& wp, double cruise = 0.3,
                       double max_omega = 0.8, double max_time = 2000.0) {
  test_support::WaypointFollower follower(wp, cruise, max_omega);
  using Step = test_support::WaypointFollower::Step;
  double t = robot.time();
  while (t < max_time) {
    double v = 0.0;
    double omega = 0.0;
    const Step step = follower.step(robot.truePose(), v, omega);
    if (step == Step::kArrived) break;
    if (step == Step::kNextWaypoint) continue;
    robot.setCommand({v, omega});
    t += 0.1;
    robot.advanceTo(t);
  }
  robot.setCommand({0.0, 0.0});
  robot.advanceTo(t + 2.0);
  return t;
}

}  // namespace p3dx::sim::testing
