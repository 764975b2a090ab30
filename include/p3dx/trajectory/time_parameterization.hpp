#pragma once
/// @file
/// Time parameterisation of a PathCurve into a reference Trajectory sampled every dt: cruise
/// speed, lowered where the heading turns fast so |omega| <= max_omega, start and end ramps
/// within max_accel (forward-backward pass over a fine arc-length grid), and in-place turns
/// (v = 0) at corners where the curve's tangent is discontinuous (pchip's stationary knots).

#include <cstddef>

#include "p3dx/trajectory/path_curve.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::trajectory {

/// Most samples a trajectory may have (28 h at dt = 0.1 s, an 80 MB CSV): a plan that would
/// need more is refused before anything is allocated for it (docs/robustness.md).
inline constexpr std::size_t kMaxTrajectorySamples = 1'000'000;
/// Most points of the fine arc-length grid (200 km of path at the default 0.01 m step).
inline constexpr std::size_t kMaxGridPoints = 20'000'000;

/// Limits of the time parameterisation, SI.
struct TimingParams {
  double speed = 0.3;       ///< cruise speed, m/s
  double max_omega = 0.8;   ///< |omega| limit, rad/s
  double max_accel = 0.3;   ///< |dv/dt| limit, m/s^2
  double dt = 0.1;          ///< sample period, s
  double grid_step = 0.01;  ///< fine grid step along the curve parameter, m
};

/// Validates the limits. @throws std::invalid_argument naming the bad field and value.
void validate(const TimingParams& params);

/// Samples the curve in time. The result starts at the first knot with v = 0 and ends at the
/// last knot with v = 0; t_k = k dt (the last sample at the arrival time, at most dt and at
/// least 2 us after the previous one); theta is the heading of motion (continuous, then wrapped to
/// (-pi, pi]); omega is the central difference of the unwrapped theta samples (one-sided at the
/// ends), so it is consistent with them; |omega| <= max_omega, 0 <= v <= speed, |dv/dt| <=
/// max_accel between samples; curvature = omega / v where v > 0 (0 in place turns); s is the arc
/// length travelled.
/// @throws std::invalid_argument for invalid params; TrajectoryError if the limits cannot be met
/// or the trajectory would exceed kMaxTrajectorySamples (or its grid kMaxGridPoints).
Trajectory timeParameterize(const PathCurve& curve, const TimingParams& params);

}  // namespace p3dx::trajectory
