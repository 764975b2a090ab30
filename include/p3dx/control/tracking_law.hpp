#pragma once
/// @file
/// The trajectory-tracking law of the original work: the linear (approximate-linearisation)
/// law for a unicycle, with the nonlinear, globally stable variant as an option, plus the
/// original's odometry handling (error caps, slow-down in sharp turns, omega compensation in
/// turns). Source: A. De Luca, G. Oriolo, M. Vendittelli, "Control of wheeled mobile robots: an
/// experimental overview", in RAMSETE, LNCIS 270, Springer 2001, section 4 (trajectory
/// tracking: linear control, nonlinear control). Pure functions; real-time safe (no allocation,
/// no exceptions).

#include "p3dx/control/twist.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::control {

/// Form of the feedback term on the cross-track error.
enum class LawForm {
  kLinear,     ///< K2 * sgn(v_ref) * e_y, K2 = b * |v_ref| (the original)
  kNonlinear,  ///< b * v_ref * sinc(e_theta) * e_y (globally asymptotically stable)
};

/// Parameters of the tracking law. Defaults chosen on the planned fifth-floor lap at 0.3 m/s,
/// 10 Hz, P3-DX limits (omega_max 1.2 rad/s): on a straight line the error dynamics have natural
/// frequency sqrt(b) * v_ref = 1.9 rad/s and damping xi = 0.7 (README, "Control maths").
struct TrackingLawParams {
  double b = 40.0;  ///< gain b > 0, 1/m^2
  double xi = 0.7;  ///< damping xi in (0, 1)
  LawForm form = LawForm::kLinear;
  bool k1_enabled = false;  ///< v = v_ref cos(e_theta) + K1 e_x (K1 = K3); else v = v_ref
  // Errors fed to the law are clamped to +-cap (the original's guard against odometry jumps);
  // a cap <= 0 disables that clamp.
  double max_e_x = 0.5;      ///< m
  double max_e_y = 0.5;      ///< m
  double max_e_theta = 0.8;  ///< rad
  // Slow-down in sharp turns: where |omega_ref| > turn_slowdown_omega, v_ref and omega_ref are
  // both scaled by max(turn_min_scale, turn_slowdown_omega / |omega_ref|) (the path's
  // curvature is kept, the robot takes the turn slower). turn_slowdown_omega <= 0 disables it.
  double turn_slowdown_omega = 0.5;  ///< rad/s
  double turn_min_scale = 0.5;       ///< in (0, 1]
  // Omega compensation in turns: where |omega_ref| >= omega_compensation_min, omega gets an
  // extra omega_compensation * omega_ref (for a robot that under-turns, e.g. wheel slip).
  double omega_compensation = 0.0;      ///< fraction of omega_ref, >= 0
  double omega_compensation_min = 0.1;  ///< rad/s
  // Slow-down on a large heading error (e.g. at a corner the reference turns on the spot):
  // v is multiplied by max(0, cos(e_theta)) (raw error), so the robot turns before it drives
  // on. Off reproduces the original's constant cruise speed.
  bool heading_slowdown = true;
};

/// The reference the law tracks at this instant (world frame).
struct Reference {
  double x = 0.0;      ///< m
  double y = 0.0;      ///< m
  double theta = 0.0;  ///< rad, heading of motion
  double v = 0.0;      ///< m/s
  double omega = 0.0;  ///< rad/s
};

/// The reference of one trajectory sample.
inline Reference referenceFromSample(const trajectory::Sample& s) {
  return {s.x, s.y, s.theta, s.v, s.omega};
}

/// The reference of one sample at a constant cruise speed (the original's constant v_ref):
/// v = v_cruise, omega = curvature * v_cruise, so the path is the same whatever the
/// trajectory's own speed profile. Use this with the nearest-point reference: the first sample
/// of a ramped trajectory has v = 0, and a robot tracking the nearest sample's own v would never
/// leave it.
inline Reference cruiseReference(const trajectory::Sample& s, double v_cruise) {
  return {s.x, s.y, s.theta, v_cruise, s.curvature * v_cruise};
}

/// The reference of one sample at the trajectory's own speed bounded to [v_floor, v_cruise]:
/// v = clamp(s.v, v_floor, v_cruise), omega = curvature * v. It keeps the planner's slow-downs
/// (to ~0 at a corner turned on the spot) while v_floor > 0 keeps the robot moving off a
/// ramp's first sample. On the planned fifth-floor lap (10 Hz, b = 40) it halves the largest
/// cross-track error of cruiseReference (0.12 m instead of 0.20-0.26 m). Precondition:
/// 0 <= v_floor <= v_cruise.
inline Reference boundedSpeedReference(const trajectory::Sample& s, double v_cruise,
                                       double v_floor) {
  const double v = s.v < v_floor ? v_floor : (s.v > v_cruise ? v_cruise : s.v);
  return {s.x, s.y, s.theta, v, s.curvature * v};
}

/// The reference with v and omega scaled by `factor` (same path, slower): how the sonar's
/// v_ref scale is applied.
inline Reference scaleReference(Reference r, double factor) {
  r.v *= factor;
  r.omega *= factor;
  return r;
}

/// Tracking errors in the robot frame: the reference position seen from the robot, and the
/// heading error. e_x ahead (+) / behind, e_y to the left (+) / right, e_theta = wrap(theta_ref -
/// theta). A robot LEFT of the path sees the reference on its right: e_y < 0.
struct TrackingErrors {
  double e_x = 0.0;      ///< m
  double e_y = 0.0;      ///< m
  double e_theta = 0.0;  ///< rad, in (-pi, pi]
};

/// Computes the robot-frame errors of `pose` with respect to `ref`.
TrackingErrors trackingErrors(const Reference& ref, const geometry::Pose2& pose);

/// Gains of the linear law for a reference velocity pair.
struct LawGains {
  double k1 = 0.0;  ///< 1/s (equals k3; used only when k1_enabled)
  double k2 = 0.0;  ///< 1/(m s): b * |v_ref|
  double k3 = 0.0;  ///< 1/s: 2 xi sqrt(omega_ref^2 + b v_ref^2)
};

/// K1 = K3 = 2 xi sqrt(omega_ref^2 + b v_ref^2), K2 = b |v_ref|.
LawGains lawGains(double v_ref, double omega_ref, double b, double xi);

/// Which turning corrections the caller forbids (the sonar's "hold heading" rule): with
/// no_left the feedback part of omega is clamped to <= 0, with no_right to >= 0. The
/// feed-forward omega_ref is never touched.
struct TurnInhibit {
  bool no_left = false;   ///< do not correct towards the left (a wall close on the left)
  bool no_right = false;  ///< do not correct towards the right
};

/// Everything the law computed, for the command and for telemetry.
struct TrackingOutput {
  Twist command;                   ///< (v, omega) before limits and sonar turn-away
  TrackingErrors errors;           ///< raw errors
  TrackingErrors capped;           ///< errors after the caps, as fed to the law
  LawGains gains;                  ///< evaluated at the (turn-scaled) reference
  double turn_scale = 1.0;         ///< slow-down factor applied to v_ref and omega_ref
  double heading_scale = 1.0;      ///< max(0, cos(e_theta)) applied to v (heading_slowdown), or 1
  double omega_feedforward = 0.0;  ///< turn-scaled omega_ref (+ compensation)
  double omega_feedback = 0.0;     ///< the K2 and K3 terms, after the turn inhibit
};

/// The tracking law. omega = omega_ref + K2 sgn(v_ref) e_y + K3 e_theta (linear) or
/// omega = omega_ref + b v_ref sinc(e_theta) e_y + K3 e_theta (nonlinear);
/// v = v_ref (constant cruise), or v_ref cos(e_theta) + K1 e_x when k1_enabled.
/// Preconditions: b > 0, xi > 0 (not checked here; validate the configuration once).
TrackingOutput trackingLaw(const Reference& ref, const geometry::Pose2& pose,
                           const TrackingLawParams& params, const TurnInhibit& inhibit = {});

/// sin(x)/x, 1 at 0, accurate near 0.
double sinc(double x);

}  // namespace p3dx::control
