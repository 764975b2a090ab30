#pragma once
/// @file
/// Velocity and acceleration limits on the command. Pure function; real-time safe.

#include "p3dx/control/twist.hpp"

namespace p3dx::control {

/// What the loop may command.
struct VelocityLimits {
  double v_max = 0.6;      ///< m/s, |v| <= v_max
  double omega_max = 1.2;  ///< rad/s, |omega| <= omega_max
  double accel_max = 0.5;  ///< m/s^2, |dv/dt| <= accel_max
  double alpha_max = 2.5;  ///< rad/s^2, |domega/dt| <= alpha_max
  /// When omega saturates, scale v by the same factor so that the curvature v/omega (the path
  /// the law asked for) is kept.
  bool preserve_curvature = true;
};

/// Clamps `desired` to the magnitude limits, then its change from `previous` over `dt` (s) to
/// the acceleration limits. dt <= 0 applies the magnitude limits only.
Twist applyLimits(const Twist& desired, const Twist& previous, double dt,
                  const VelocityLimits& limits);

}  // namespace p3dx::control
