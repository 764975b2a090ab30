#pragma once
/// @file
/// The control loop's avoidance step, between the tracker's command and the robot: the
/// avoidance::Guard (the stop zone on the sonar returns, the local obstacle layer, waiting,
/// bumps) over the static map. Built once per run from the `avoidance` section (the
/// configuration space's distance field of the map is computed here, not on the loop thread);
/// step() is real-time safe. Not thread-safe: the loop thread owns it.

#include <cstdint>

#include "p3dx/avoidance/guard.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/robot/robot_interface.hpp"

namespace p3dx::daemon {

/// The guard over the map of the run.
class AvoidanceStep {
 public:
  /// @param grid the run's map (copied into the step's configuration space).
  /// @param cspace the planner's robot radius and margin.
  AvoidanceStep(const avoidance::AvoidanceParams& params, const map::OccupancyGrid& grid,
                const map::ConfigSpaceParams& cspace);

  /// One cycle: the tracker's `desired` command at the controller's world `pose`, the robot's
  /// report `state` (odometry, sonar, bumpers) at the loop clock `now_s`. Real-time safe.
  const avoidance::GuardOutput& step(const geometry::Pose2& pose, const robot::RobotState& state,
                                     double now_s, const robot::VelocityCommand& desired);

  /// Time held by the stop zone so far, s; bumps handled so far.
  double waitedSeconds() const { return guard_.waitedSeconds(); }
  std::uint64_t bumps() const { return guard_.bumps(); }
  const avoidance::Guard& guard() const { return guard_; }

 private:
  map::ConfigSpace map_;
  avoidance::Guard guard_;
  avoidance::GuardOutput out_;
};

}  // namespace p3dx::daemon
