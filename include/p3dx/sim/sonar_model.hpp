#pragma once
/// @file
/// The sonar model: a reading is the range to the first echoing obstacle inside the cone,
/// sampled by a few rays; a ray whose incidence angle exceeds the threshold is a specular miss
/// (no echo from it); Gaussian range noise; clamped to [min_range, max_range], max_range meaning
/// no echo (the Pioneer convention, 5000 mm).

#include <random>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/p3dx_params.hpp"
#include "p3dx/robot/sonar_sequence.hpp"
#include "p3dx/sim/world.hpp"

namespace p3dx::sim {

/// Sonar model parameters.
struct SonarParams {
  double half_angle = 12.5 * geometry::kPi / 180.0;     ///< rad, half-width of the cone
  int rays = 7;                                         ///< rays across the cone (>= 1, odd best)
  double min_range = robot::kSonarMinRange;             ///< m; closer echoes read this
  double max_range = robot::kSonarMaxRange;             ///< m; no echo reads this
  double noise_sigma = 0.01;                            ///< m, constant part of the noise s.d.
  double noise_relative = 0.01;                         ///< noise s.d. per metre of range
  double max_incidence = 60.0 * geometry::kPi / 180.0;  ///< rad; beyond it a ray has no echo
  double dropout = 0.0;                       ///< probability a reading is lost (no echo), [0, 1]
  double period = robot::kSonarFiringPeriod;  ///< s between successive firings (one sonar each)
  /// The firing order (ARCOS POLLING; `robot.sonar_sequence`), repeated: the n-th firing is
  /// sonar sequence[n mod size].
  robot::SonarSequence sequence = robot::defaultSonarSequence();
};

/// Noise-free reading of one sonar at `mount` (robot frame) on a robot at `pose` (world), the
/// people where they are now: the shortest echoing ray's range, or max_range. Pure and real-time
/// safe.
double sonarRangeExact(const World& world, const geometry::Pose2& pose,
                       const geometry::Pose2& mount, const SonarParams& params);

/// A noisy reading: sonarRangeExact plus noise and dropout from `rng`, clamped to
/// [min_range, max_range] (a no-echo reading stays exactly max_range).
double sonarRangeNoisy(const World& world, const geometry::Pose2& pose,
                       const geometry::Pose2& mount, const SonarParams& params,
                       std::mt19937_64& rng);

}  // namespace p3dx::sim
