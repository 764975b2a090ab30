#pragma once
/// @file
/// How far a localizer's estimate can be trusted: the filter's confidence (the spread of its
/// set and the trend of how well it explains the readings, after augmented MCL: Thrun, Burgard,
/// Fox, "Probabilistic Robotics", 2005, table 8.3), the rule that turns those figures into a
/// Confidence, and the speed scale the control loop applies for it. Pure functions.

#include <cstdint>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::localization {

/// How far the estimate can be trusted (docs/localization.md, "Health and recovery").
enum class Confidence : std::int8_t {
  kLocalized = 0,  ///< a tight set that explains what the sonars see
  kUncertain = 1,  ///< a wide set, or the readings fit worse than they used to
  kLost = 2,       ///< the set is spread over the map, or the readings fit far worse
};

/// "localized", "uncertain", "lost" ("unknown" for any other value).
const char* confidenceName(Confidence confidence);

/// The filter's own view of its estimate, after the last measurement update.
struct Health {
  Confidence confidence = Confidence::kLocalized;
  /// Weighted mean likelihood of one beam (the mixture z_hit * hit + z_rand / range, before
  /// tempering, every beam of the update, skipped or not) over the set: how well the belief
  /// explains the readings. 0 before the first measurement update.
  double likelihood = 0.0;
  /// Slow and fast exponential averages of `likelihood` (augmented MCL; ROS AMCL's
  /// recovery_alpha_slow / recovery_alpha_fast).
  double w_slow = 0.0;
  double w_fast = 0.0;
  /// w_fast / w_slow: below 1 the readings fit worse lately than on average (1 until known).
  double ratio = 1.0;
  /// Effective sample size of the last weighting over the particle count, 0..1.
  double n_eff_fraction = 1.0;
  /// Weight fraction of the set in the cluster the estimate is the mean of (0..1): 1 for a
  /// single tight set, small for a set spread over the map.
  double cluster_weight = 1.0;
  /// Fraction of the set replaced by recovery particles at the last update (0..1).
  double injected_fraction = 0.0;
  std::uint64_t injected = 0;  ///< recovery particles injected so far
  std::uint64_t resets = 0;    ///< resetTo() and resetGlobal() calls so far
  /// A relocalization sweep is gathering readings (Localizer::startSweep()).
  bool sweeping = false;
  std::uint64_t sweeps = 0;  ///< relocalization sweeps finished so far
  /// m: how far the last finished sweep moved the estimate (0 when it kept the belief).
  double sweep_moved = 0.0;
  int sweep_modes = 0;  ///< places the last finished sweep kept as hypotheses
  /// Path checks done, and those that found the belief wrong and re-initialised it
  /// (McLParams::path_check).
  std::uint64_t path_checks = 0;
  std::uint64_t path_relocalizations = 0;
  std::uint64_t path_searches = 0;  ///< path checks that searched (the others scored the belief)
  /// Tempered log-likelihood by which the best alternative beat the belief at the last path
  /// check (negative: the belief explained the window best).
  double path_margin = 0.0;
  /// Share of the window's readings the last path check left out as an unmapped obstacle's
  /// (McLParams::path_unmapped).
  double path_unmapped = 0.0;
  /// Path checks whose result the update due to apply it had to wait for (the check had not
  /// ended: McLParams::path_check_delay too short for the machine's load), and the longest such
  /// wait, s of wall time. Timing figures: they vary from run to run, the results do not.
  std::uint64_t path_check_waits = 0;
  double path_check_max_wait_s = 0.0;
};

/// Where the confidence levels start.
struct ConfidenceParams {
  double uncertain_radius = 0.5;  ///< m: a cluster 1-sigma position radius beyond this is uncertain
  double uncertain_weight = 0.7;  ///< a cluster holding less of the set's weight is uncertain
  double lost_weight = 0.4;       ///< ... less than this is lost
  double uncertain_ratio = 0.5;   ///< w_fast / w_slow below this is uncertain
  double lost_ratio = 0.3;        ///< ... below this is lost
};

/// Checks the thresholds (uncertain_radius > 0, 0 <= lost_weight <= uncertain_weight <= 1,
/// 0 <= lost_ratio <= uncertain_ratio <= 1). @throws std::invalid_argument naming the field
/// and the value.
void validate(const ConfidenceParams& params);

/// The confidence of an estimate whose cluster has 1-sigma position radius `position_radius`
/// (m) and holds `cluster_weight` of the set, with readings fitting at `ratio` = w_fast /
/// w_slow: the worst of the criteria.
Confidence assessConfidence(double position_radius, double cluster_weight, double ratio,
                            const ConfidenceParams& params);

/// Speed factors of the control loop per confidence (both in [0, 1]).
struct SpeedScales {
  double uncertain = 0.5;  ///< while uncertain
  double lost = 0.25;      ///< while lost (> 0: the filter needs motion to find itself again)
};

/// The factor on the commanded (v, omega) for a confidence: 1 when localized.
double speedScale(Confidence confidence, const SpeedScales& scales);

/// True when a reset to `robot_world` with these standard deviations is valid: a finite pose,
/// finite stds >= 0.
bool validReset(const geometry::Pose2& robot_world, double std_x, double std_y, double std_theta);

}  // namespace p3dx::localization
