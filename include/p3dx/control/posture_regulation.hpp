#pragma once
/// @file
/// Posture regulation into a final pose (position and heading), for when the reference has
/// ended: the polar-coordinates law of M. Aicardi, G. Casalino, A. Bicchi, A. Balestrino,
/// "Closed loop steering of unicycle-like vehicles via Lyapunov techniques", IEEE Robotics &
/// Automation Magazine 2(1), 1995. Pure function; real-time safe.

#include "p3dx/control/twist.hpp"
#include "p3dx/geometry/pose2.hpp"

namespace p3dx::control {

/// Gains of the polar law (all > 0) and output bounds.
struct PostureParams {
  double k_rho = 0.4;                ///< gamma, 1/s: v = gamma cos(alpha) rho
  double k_alpha = 1.5;              ///< k, 1/s
  double k_phi = 1.0;                ///< h, weight of the final-heading error
  double v_max = 0.3;                ///< m/s, |v| is clamped to this
  bool allow_reverse = true;         ///< false: v is clamped to >= 0 (turns on the spot first)
  double position_tolerance = 0.02;  ///< m, below this only the heading is regulated
  double heading_gain = 1.5;         ///< 1/s, omega = gain * heading error inside the tolerance
};

/// Polar coordinates of the robot with respect to the goal (Aicardi's e, alpha, theta).
struct PolarError {
  double rho = 0.0;    ///< m, distance to the goal
  double alpha = 0.0;  ///< rad, bearing of the goal in the robot frame
  double phi = 0.0;    ///< rad, direction robot->goal relative to the goal heading
};

/// Output of the regulator.
struct PostureOutput {
  Twist command;
  PolarError error;
  double heading_error = 0.0;  ///< rad, wrap(goal.theta - pose.theta)
};

/// v = k_rho cos(alpha) rho, omega = k_alpha alpha + k_rho (sin(alpha) cos(alpha) / alpha)
/// (alpha + k_phi phi): drives rho, alpha and phi to 0, i.e. the robot to `goal` with heading
/// goal.theta. Inside position_tolerance it only turns to the goal heading.
PostureOutput postureRegulation(const geometry::Pose2& goal, const geometry::Pose2& pose,
                                const PostureParams& params);

}  // namespace p3dx::control
