#pragma once
/// @file
/// A velocity command of a unicycle / differential-drive robot in its own frame.

namespace p3dx::control {

/// Forward and yaw velocity (robot frame). The control module's own type so that it does not
/// depend on the robot module; it maps 1:1 onto robot::VelocityCommand.
struct Twist {
  double v = 0.0;      ///< m/s, + forward
  double omega = 0.0;  ///< rad/s, + counter-clockwise (turning left)
};

}  // namespace p3dx::control
