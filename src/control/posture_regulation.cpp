#include "p3dx/control/posture_regulation.hpp"

#include <algorithm>
#include <cmath>

#include "p3dx/control/tracking_law.hpp"  // sinc

namespace p3dx::control {

PostureOutput postureRegulation(const geometry::Pose2& goal, const geometry::Pose2& pose,
                                const PostureParams& params) {
  PostureOutput out;
  const double dx = goal.x - pose.x;
  const double dy = goal.y - pose.y;
  out.error.rho = std::hypot(dx, dy);
  out.heading_error = geometry::wrapAngle(goal.theta - pose.theta);
  if (out.error.rho < params.position_tolerance) {
    // Close enough: only turn to the final heading (alpha and phi are ill-defined here).
    out.command.omega = params.heading_gain * out.heading_error;
    return out;
  }
  const double psi = std::atan2(dy, dx);  // direction robot -> goal
  out.error.alpha = geometry::wrapAngle(psi - pose.theta);
  out.error.phi = geometry::wrapAngle(psi - goal.theta);
  const double a = out.error.alpha;
  const double ca = std::cos(a);
  double v = params.k_rho * ca * out.error.rho;
  // sin(a) cos(a) / a = sinc(a) cos(a): smooth at a = 0.
  const double omega =
      params.k_alpha * a + params.k_rho * sinc(a) * ca * (a + params.k_phi * out.error.phi);
  v = std::clamp(v, params.allow_reverse ? -params.v_max : 0.0, params.v_max);
  out.command = {v, omega};
  return out;
}

}  // namespace p3dx::control
