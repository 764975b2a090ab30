#pragma once
/// @file
/// The simple heading controller the simulated laps of the tests and trials drive with: towards
/// the current waypoint at cruise * cos^3(heading error), turning at 1.5 * error within
/// +-max_omega, slowing into the last waypoint. Not the daemon's tracker: a reference driver.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::test_support {

class WaypointFollower {
 public:
  enum class Step {
    kDrive,         ///< v and omega hold the command
    kNextWaypoint,  ///< the target was reached and the next one is the target now; no command
    kArrived,       ///< within 0.05 m of the last waypoint
  };

  /// Starts towards waypoints[1] (the robot starts at waypoints[0]). cruise m/s, max_omega rad/s.
  WaypointFollower(std::vector<Eigen::Vector2d> waypoints, double cruise, double max_omega);

  /// One decision from @p pose; v (m/s) and omega (rad/s) are set for kDrive only.
  Step step(const geometry::Pose2& pose, double& v, double& omega);

 private:
  std::vector<Eigen::Vector2d> waypoints_;
  double cruise_;
  double max_omega_;
  std::size_t target_ = 1;
};

}  // namespace p3dx::test_support
