#pragma once
/// @file
/// Wheel-encoder odometry of the simulated robot and its error models. The encoders see the
/// true wheel travel distorted by slip in turns, a wheel-radius mismatch and random noise; the
/// odometry integrates them with a (possibly wrong) wheelbase, as the robot's firmware does.

#include <cstdint>
#include <random>
#include <string>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::sim {

/// The named error profiles of the config key `sim.odometry_error`.
enum class OdometryErrorKind { kNone, kNominal, kField };

/// Parameters of the encoder/odometry error model. All fractions are dimensionless.
struct OdometryErrorParams {
  /// Random wheel noise: each wheel's encoder travel gets N(0, wheel_noise^2 * |travel|) added,
  /// units sqrt(m) (independent of the step size).
  double wheel_noise = 0.0;
  /// Encoder travel = true wheel travel * (1 + error): the wheel's true radius differs from the
  /// one the firmware assumes by this fraction.
  double left_radius_error = 0.0;
  double right_radius_error = 0.0;  ///< as left_radius_error, for the right wheel
  /// The odometry integrates with wheelbase * (1 + wheelbase_error).
  double wheelbase_error = 0.0;
  /// Slip in turns: the wheels' differential travel exceeds the ground's by the fraction
  /// turn_slip * |omega| (omega in rad/s, the fraction capped at 0.5): odometry over-counts turns.
  double turn_slip = 0.0;
};

/// The preset of a named profile: kNone all zero; kNominal small random noise only;
/// kField the systematic errors calibrated so that odometry alone drifts about 2 m over the
/// fifth-floor lap (README, "The simulator", gives the calibration), plus the nominal noise.
OdometryErrorParams odometryErrorPreset(OdometryErrorKind kind);

/// Parses "none" | "nominal" | "field"; false (output untouched) for anything else.
bool parseOdometryErrorKind(const std::string& text, OdometryErrorKind& kind);

/// "none" | "nominal" | "field".
std::string toString(OdometryErrorKind kind);

/// Encoders + odometry integrator. Owns its seeded random source. Real-time safe.
class Odometer {
 public:
  /// @param wheelbase true wheelbase, m (> 0). @param seed of the noise source.
  Odometer(double wheelbase, const OdometryErrorParams& params, std::uint64_t seed);

  /// Accounts for dt seconds of true motion at (v, omega) (m/s, rad/s, constant over dt).
  void step(double v, double omega, double dt);

  /// Pose in the odometry frame ((0, 0, 0) at construction).
  const geometry::Pose2& pose() const { return pose_; }
  /// Forward speed and yaw rate measured by the encoders over the last step.
  double v() const { return v_; }
  double omega() const { return omega_; }
  /// Accumulated encoder travel of each wheel, m (what ENCODERpac counts, times the tick size).
  double leftTravel() const { return left_travel_; }
  double rightTravel() const { return right_travel_; }

 private:
  double wheelbase_;
  OdometryErrorParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  geometry::Pose2 pose_;
  double v_ = 0.0;
  double omega_ = 0.0;
  double left_travel_ = 0.0;
  double right_travel_ = 0.0;
};

}  // namespace p3dx::sim
