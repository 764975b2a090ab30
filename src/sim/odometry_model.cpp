#include "p3dx/sim/odometry_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "p3dx/sim/kinematics.hpp"

namespace p3dx::sim {

namespace {
// Nominal random noise, sqrt(m): drift of a few centimetres over a 110 m lap.
constexpr double kNominalWheelNoise = 3.0e-5;
}  // namespace

OdometryErrorParams odometryErrorPreset(OdometryErrorKind kind) {
  OdometryErrorParams p;
  switch (kind) {
    case OdometryErrorKind::kNone:
      break;
    case OdometryErrorKind::kNominal:
      p.wheel_noise = kNominalWheelNoise;
      break;
    case OdometryErrorKind::kField:
      p.wheel_noise = kNominalWheelNoise;
      p.left_radius_error = 0.0015;
      p.right_radius_error = 0.002;
      p.wheelbase_error = -0.006;
      p.turn_slip = 0.01;
      break;
  }
  return p;
}

bool parseOdometryErrorKind(const std::string& text, OdometryErrorKind& kind) {
  if (text == "none") {
    kind = OdometryErrorKind::kNone;
  } else if (text == "nominal") {
    kind = OdometryErrorKind::kNominal;
  } else if (text == "field") {
    kind = OdometryErrorKind::kField;
  } else {
    return false;
  }
  return true;
}

std::string toString(OdometryErrorKind kind) {
  switch (kind) {
    case OdometryErrorKind::kNone:
      return "none";
    case OdometryErrorKind::kNominal:
      return "nominal";
    case OdometryErrorKind::kField:
      return "field";
  }
  return "none";
}

Odometer::Odometer(double wheelbase, const OdometryErrorParams& params, std::uint64_t seed)
    : wheelbase_(wheelbase), params_(params), rng_(seed) {
  if (!(wheelbase > 0.0)) {
    throw std::invalid_argument("Odometer: wheelbase must be > 0, got " +
                                std::to_string(wheelbase));
  }
  if (!(params.wheel_noise >= 0.0)) {
    throw std::invalid_argument("Odometer: wheel_noise must be >= 0, got " +
                                std::to_string(params.wheel_noise));
  }
  if (!(1.0 + params.wheelbase_error > 0.0)) {
    throw std::invalid_argument("Odometer: wheelbase_error must be > -1, got " +
                                std::to_string(params.wheelbase_error));
  }
}

void Odometer::step(double v, double omega, double dt) {
  if (dt <= 0.0) return;
  // True ground travel of each wheel.
  const WheelSpeeds w = twistToWheels(v, omega, wheelbase_);
  const double mean = 0.5 * (w.left + w.right) * dt;
  double half_diff = 0.5 * (w.right - w.left) * dt;
  // Slip in turns: the wheels turn more than the ground moves.
  const double slip = std::min(0.5, params_.turn_slip * std::abs(omega));
  half_diff *= 1.0 + slip;
  double left = (mean - half_diff) * (1.0 + params_.left_radius_error);
  double right = (mean + half_diff) * (1.0 + params_.right_radius_error);
  if (params_.wheel_noise > 0.0) {
    left += params_.wheel_noise * std::sqrt(std::abs(left)) * normal_(rng_);
    right += params_.wheel_noise * std::sqrt(std::abs(right)) * normal_(rng_);
  }
  left_travel_ += left;
  right_travel_ += right;
  // Firmware-side integration with the assumed wheelbase.
  const double ds = 0.5 * (left + right);
  const double dtheta = (right - left) / (wheelbase_ * (1.0 + params_.wheelbase_error));
  pose_ = integrateArc(pose_, ds, dtheta);
  v_ = ds / dt;
  omega_ = dtheta / dt;
}

}  // namespace p3dx::sim
