#include "p3dx/sim/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace p3dx::sim {

VelocityLimits unlimited() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {kInf, kInf, kInf, kInf, kInf, kInf};
}

geometry::Pose2 integrateArc(const geometry::Pose2& pose, double ds, double dtheta) {
  const double half = 0.5 * dtheta;
  // sinc(half) with a Taylor series near zero to keep straight lines exact.
  const double sinc = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = ds * sinc;
  const double heading = pose.theta + half;
  return {pose.x + chord * std::cos(heading), pose.y + chord * std::sin(heading),
          geometry::wrapAngle(pose.theta + dtheta)};
}

namespace {

// One axis of limitVelocity: |x| grows at `up`, shrinks at `down` (per second).
double rampAxis(double current, double target, double up, double down, double dt) {
  if (current == target) return target;
  // Part of the motion that reduces |current| (towards zero) uses `down`.
  const bool shrinking = (current > 0.0 && target < current) || (current < 0.0 && target > current);
  if (shrinking) {
    const double step = down * dt;
    if (std::abs(target - current) <= step) return target;
    double next = current + (target > current ? step : -step);
    // Crossing zero: the rest of the step would be acceleration; keep it simple and stop at 0
    // for this step (the next step accelerates), which stays within both limits.
    if ((current > 0.0 && next < 0.0) || (current < 0.0 && next > 0.0)) next = 0.0;
    return next;
  }
  const double step = up * dt;
  if (std::abs(target - current) <= step) return target;
  return current + (target > current ? step : -step);
}

}  // namespace

robot::VelocityCommand limitVelocity(const robot::VelocityCommand& current,
                                     const robot::VelocityCommand& target,
                                     const VelocityLimits& limits, double dt) {
  const double v_target = std::clamp(target.v, -limits.max_v, limits.max_v);
  const double w_target = std::clamp(target.omega, -limits.max_omega, limits.max_omega);
  const double decel = std::max(limits.decel, std::min(target.decel, limits.decel_top));
  return {rampAxis(current.v, v_target, limits.accel, decel, dt),
          rampAxis(current.omega, w_target, limits.rot_accel, limits.rot_decel, dt)};
}

}  // namespace p3dx::sim
