#pragma once
/// @file
/// The control module's name for the velocity command it computes: the robot's own
/// robot::VelocityCommand (one type, so a command goes to RobotInterface::write unconverted).

#include "p3dx/robot/velocity_command.hpp"

namespace p3dx::control {

/// Forward and yaw velocity (robot frame): v m/s, + forward; omega rad/s, + counter-clockwise.
using Twist = robot::VelocityCommand;

}  // namespace p3dx::control
