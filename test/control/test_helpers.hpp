#pragma once
// Reference trajectories and a unicycle integrator for the control tests.

#include <cmath>
#include <cstddef>

#include "p3dx/control/limits.hpp"
#include "p3dx/control/twist.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::control::test {

/// Straight line from (0, 0) along +x at speed v, samples every dt for `duration` s.
inline trajectory::Trajectory straightLine(double v, double dt, double duration) {
  trajectory::Trajectory traj;
  const auto n = static_cast<std::size_t>(duration / dt) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    traj.push_back({t, v * t, 0.0, 0.0, v, 0.0, 0.0, v * t});
  }
  return traj;
}

/// Counter-clockwise circle of radius r about the origin, starting at (r, 0) heading +y.
inline trajectory::Trajectory circle(double r, double v, double dt, double duration) {
  trajectory::Trajectory traj;
  const double omega = v / r;
  const auto n = static_cast<std::size_t>(duration / dt) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    const double a = omega * t;
    traj.push_back({t, r * std::cos(a), r * std::sin(a), geometry::wrapAngle(a + geometry::kPi / 2),
                    v, omega, 1.0 / r, v * t});
  }
  return traj;
}

/// Exact unicycle motion under constant (v, omega) for dt.
inline geometry::Pose2 integrate(const geometry::Pose2& p, const Twist& u, double dt) {
  if (std::abs(u.omega) < 1e-9) {
    return {p.x + u.v * dt * std::cos(p.theta), p.y + u.v * dt * std::sin(p.theta), p.theta};
  }
  const double th = p.theta + u.omega * dt;
  const double r = u.v / u.omega;
  return {p.x + r * (std::sin(th) - std::sin(p.theta)),
          p.y - r * (std::cos(th) - std::cos(p.theta)), geometry::wrapAngle(th)};
}

}  // namespace p3dx::control::test
