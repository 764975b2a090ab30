#include "p3dx/control/tracking_law.hpp"

#include <algorithm>
#include <cmath>

namespace p3dx::control {
namespace {

double capped(double value, double cap) {
  return cap > 0.0 ? std::clamp(value, -cap, cap) : value;
}

double sign(double x) {
  return static_cast<double>((x > 0.0) - (x < 0.0));
}

}  // namespace

double sinc(double x) {
  // Taylor series below 1e-4: the relative error of 1 - x^2/6 is < 1e-17 there.
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

TrackingErrors trackingErrors(const Reference& ref, const geometry::Pose2& pose) {
  const double dx = ref.x - pose.x;
  const double dy = ref.y - pose.y;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  return {c * dx + s * dy, -s * dx + c * dy, geometry::wrapAngle(ref.theta - pose.theta)};
}

LawGains lawGains(double v_ref, double omega_ref, double b, double xi) {
  LawGains g;
  g.k2 = b * std::abs(v_ref);
  g.k3 = 2.0 * xi * std::sqrt(omega_ref * omega_ref + b * v_ref * v_ref);
  g.k1 = g.k3;
  return g;
}

TrackingOutput trackingLaw(const Reference& ref, const geometry::Pose2& pose,
                           const TrackingLawParams& params, const TurnInhibit& inhibit) {
  TrackingOutput out;
  out.errors = trackingErrors(ref, pose);
  out.capped = {capped(out.errors.e_x, params.max_e_x), capped(out.errors.e_y, params.max_e_y),
                capped(out.errors.e_theta, params.max_e_theta)};

  // Slow-down in sharp turns: same path, lower speed.
  const double abs_omega = std::abs(ref.omega);
  if (params.turn_slowdown_omega > 0.0 && abs_omega > params.turn_slowdown_omega) {
    out.turn_scale = std::max(params.turn_min_scale, params.turn_slowdown_omega / abs_omega);
  }
  const double v_ref = ref.v * out.turn_scale;
  const double omega_ref = ref.omega * out.turn_scale;

  out.gains = lawGains(v_ref, omega_ref, params.b, params.xi);
  const TrackingErrors& e = out.capped;

  double feedback = out.gains.k3 * e.e_theta;
  if (params.form == LawForm::kLinear) {
    feedback += out.gains.k2 * sign(v_ref) * e.e_y;
  } else {
    feedback += params.b * v_ref * sinc(e.e_theta) * e.e_y;
  }
  if (inhibit.no_left) feedback = std::min(feedback, 0.0);
  if (inhibit.no_right) feedback = std::max(feedback, 0.0);

  double feedforward = omega_ref;
  if (params.omega_compensation > 0.0 && std::abs(omega_ref) >= params.omega_compensation_min) {
    feedforward += params.omega_compensation * omega_ref;
  }
  out.omega_feedforward = feedforward;
  out.omega_feedback = feedback;

  out.command.omega = feedforward + feedback;
  out.command.v = params.k1_enabled ? v_ref * std::cos(e.e_theta) + out.gains.k1 * e.e_x : v_ref;
  if (params.heading_slowdown) {
    out.heading_scale = std::max(0.0, std::cos(out.errors.e_theta));
    out.command.v *= out.heading_scale;
  }
  return out;
}

}  // namespace p3dx::control
