#pragma once
/// @file
/// Differential-drive (unicycle) kinematics of the simulated P3-DX: exact arc integration,
/// velocity and acceleration limits, wheel-speed conversions. Pure functions, real-time safe.

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/robot_interface.hpp"

namespace p3dx::sim {

/// The P3-DX's effective wheelbase (distance between the wheel contact points), metres.
/// From ARIA's DiffConvFactor 0.0056 rad/s per mm/s of wheel-speed half-difference: 2 / 0.0056 mm.
inline constexpr double kP3dxWheelbase = 0.357;

/// Velocity and acceleration limits applied by the simulated robot (ARCOS p3dx-sh defaults:
/// TransVelMax 1500 mm/s, RotVelMax 300 deg/s, TransAccel/Decel 300 mm/s^2, RotAccel/Decel
/// 100 deg/s^2). Set an acceleration to infinity to disable its limit.
struct VelocityLimits {
  double max_v = 1.5;                                ///< m/s, |v| bound
  double max_omega = 300.0 * geometry::kPi / 180.0;  ///< rad/s, |omega| bound
  double accel = 0.3;                                ///< m/s^2 when |v| grows
  double decel = robot::kTransDecel;                 ///< m/s^2 when |v| shrinks
  double decel_top = robot::kTransAccTop;            ///< m/s^2: the most a command's decel gets
  double rot_accel = 100.0 * geometry::kPi / 180.0;  ///< rad/s^2 when |omega| grows
  double rot_decel = 100.0 * geometry::kPi / 180.0;  ///< rad/s^2 when |omega| shrinks
};

/// Limits that never bind (for exact-kinematics tests).
VelocityLimits unlimited();

/// Left and right wheel ground speeds, m/s.
struct WheelSpeeds {
  double left = 0.0;   ///< m/s, left wheel
  double right = 0.0;  ///< m/s, right wheel
};

/// Moves `pose` along a circular arc (or a straight line) of length `ds` (m, signed) while
/// turning by `dtheta` (rad). Exact for constant curvature: chord ds * sinc(dtheta/2) along the
/// mid-heading. Theta of the result is wrapped.
geometry::Pose2 integrateArc(const geometry::Pose2& pose, double ds, double dtheta);

/// Pose after driving constant (v, omega) for dt seconds from `pose` (exact).
inline geometry::Pose2 integrateTwist(const geometry::Pose2& pose, double v, double omega,
                                      double dt) {
  return integrateArc(pose, v * dt, omega * dt);
}

/// Moves `current` towards `target` by at most the accelerations of `limits` over dt, after
/// clamping `target` to max_v / max_omega. Speeding up through zero uses decel down to 0 then
/// accel (as ARCOS does). A `target.decel` above `limits.decel` slows v at that rate, at most
/// `decel_top` (the client's SETA).
robot::VelocityCommand limitVelocity(const robot::VelocityCommand& current,
                                     const robot::VelocityCommand& target,
                                     const VelocityLimits& limits, double dt);

/// Wheel speeds of a twist for a wheelbase (m).
inline WheelSpeeds twistToWheels(double v, double omega, double wheelbase) {
  return {v - 0.5 * omega * wheelbase, v + 0.5 * omega * wheelbase};
}

/// Twist of wheel speeds (VEL2 recomposition).
inline robot::VelocityCommand wheelsToTwist(const WheelSpeeds& w, double wheelbase) {
  return {0.5 * (w.left + w.right), (w.right - w.left) / wheelbase};
}

}  // namespace p3dx::sim
