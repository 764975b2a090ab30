#pragma once
/// @file
/// The collision monitor: the last word on a velocity command before it goes to the robot. It
/// sees obstacle points (sonar returns, robot frame) and the robot's rectangular footprint, and
///
/// - stops: never drives towards a point the footprint would reach within `stop_distance` of
///   travel along the commanded arc (footprint-aware: a return beside the path does not stop it);
/// - slows: scales v so that the time to reach the stop distance stays above `slow_time`
///   (the approach by time to collision of Nav2's collision monitor);
/// - keeps turning in place when the footprint's rotation sweeps no point.
///
/// A forward command is checked against the points ahead, a reverse one against the points
/// behind (the P3-DX's front ring sees none: reverse relies on the caller's map points).
/// Pure function, allocation-free, real-time safe.

#include <cstddef>

#include <Eigen/Core>

#include "p3dx/robot/robot_interface.hpp"

namespace p3dx::control {

/// The robot's rectangle (robot frame: x forward from the wheel axle, y left), m.
struct MonitorFootprint {
  double front = robot::kFrontOfAxle;
  double rear = robot::kRearOfAxle;
  double width = robot::kRobotWidth;
};

/// Thresholds of the collision monitor.
struct CollisionMonitorParams {
  MonitorFootprint footprint;
  double stop_distance = 0.25;  ///< m of travel left before a point: stop (> 0)
  double slow_time = 1.5;       ///< s: v <= (travel left - stop_distance) / slow_time
  double v_creep = 0.04;        ///< m/s: the slowdown never asks for less than this (> 0)
  double side_margin = 0.05;    ///< m added to each side of the footprint for the swept path
  double horizon = 3.0;         ///< m of travel checked ahead
  double turn_margin = 0.03;    ///< m: a point this close to the rotating footprint stops a turn
  double turn_lookahead = 0.5;  ///< s of turning in place checked
};

/// What the monitor decided.
enum class MonitorState {
  kFree,  ///< nothing in the way: the command passes unchanged
  kSlow,  ///< v reduced by time to collision
  kStop,  ///< v zeroed (something within stop_distance of travel)
};

/// The monitor's output.
struct MonitorResult {
  robot::VelocityCommand command;
  MonitorState state = MonitorState::kFree;
  double travel_to_contact = 1e9;  ///< m along the commanded arc to the first point (1e9: none)
  bool turn_blocked = false;       ///< the turn in place was dropped
};

/// Arc length (m, >= 0) the footprint can travel along the arc of curvature `curvature`
/// (1/m, + left; for reverse travel pass direction = -1) before `point` (robot frame) enters
/// the footprint grown by `side_margin` on each side; `horizon` when it never does within it.
/// A point already inside gives 0.
double travelToContact(const Eigen::Vector2d& point, double curvature, int direction,
                       const MonitorFootprint& footprint, double side_margin, double horizon);

/// The stop zone's turn check: true when turning on the spot by `angle` rad (signed, + left),
/// checked at `steps` equal steps, brings a point (robot frame) that is outside the footprint
/// grown by `turn_margin` inside it. monitorCommand drops a turn in place when this holds for
/// omega * turn_lookahead in kTurnSteps steps; a planner asks it along a whole turn so that a
/// plan never starts with a turn the stop zone will stop.
bool turnSweepsPoint(const Eigen::Vector2d* points, std::size_t count, double angle, int steps,
                     const CollisionMonitorParams& params);

/// Steps of monitorCommand's turn check over omega * turn_lookahead.
inline constexpr int kTurnSteps = 8;

/// Applies the monitor to `command` against `points` (robot frame, m; `count` of them).
MonitorResult monitorCommand(const robot::VelocityCommand& command, const Eigen::Vector2d* points,
                             std::size_t count, const CollisionMonitorParams& params);

}  // namespace p3dx::control
