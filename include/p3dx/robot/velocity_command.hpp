#pragma once
/// @file
/// The one velocity command of the project: what the control module computes and what a robot
/// (robot::RobotInterface::write) executes.

namespace p3dx::robot {

/// Forward and yaw velocity in the robot frame.
struct VelocityCommand {
  double v = 0.0;      ///< m/s, + forward
  double omega = 0.0;  ///< rad/s, + counter-clockwise (turning left)
  /// m/s^2 the robot slows down at to reach v, when it asks for more than the robot's own
  /// setting (the stop zone's emergency stop); 0: the robot's own (ARCOS TransDecel, SETA).
  double decel = 0.0;
};

}  // namespace p3dx::robot
