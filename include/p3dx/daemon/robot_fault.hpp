#pragma once
/// @file
/// The fault classifier of the control loop: which robot reports forbid driving on, named as
/// the run's summary and P3DX_STATUS name them. Pure functions.

#include "p3dx/robot/robot_interface.hpp"

namespace p3dx::daemon {

/// Why a read failed: "link" (kError: lost or stale link) or "no data" (kNotReady). The loop
/// stops the robot and waits for the link up to its link timeout. nullptr for kOk.
const char* readFault(robot::Status status);

/// Why the robot's own state ends the run: "stop button", "bumper", "stall" or "motors
/// disabled" (in that order of precedence); nullptr when the robot may drive. With
/// `bumps_handled` (the avoidance step stops, backs off and goes on after a bump) the bumper
/// and stall flags are not faults.
const char* robotFault(const robot::RobotState& state, bool bumps_handled = false);

}  // namespace p3dx::daemon
