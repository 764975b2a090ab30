#pragma once
/// @file
/// The small interface the daemon uses to know where the robot is in the world: fed with
/// odometry and sonar, it answers a world pose estimate, its spread and the map <- odom
/// correction. Implementations: OdometryOnly (dead reckoning) and ParticleFilter (MCL).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/localization/health.hpp"
#include "p3dx/robot/robot_interface.hpp"

namespace p3dx::localization {

/// The 8 front sonar readings of one robot state.
using SonarArray = std::array<robot::SonarReading, robot::kNumFrontSonars>;

/// Uncertainty of an estimate.
struct Spread {
  /// Weighted covariance of (x, y, theta) in m^2, m*rad, rad^2 (theta deviations wrapped).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double std_x = 0.0;      ///< m
  double std_y = 0.0;      ///< m
  double std_theta = 0.0;  ///< rad
  /// Square root of the largest eigenvalue of the xy covariance, m (1-sigma position radius).
  double position_radius = 0.0;
  int particles = 0;   ///< particle count (0 for OdometryOnly)
  double n_eff = 0.0;  ///< effective sample size after the last update
};

/// One hypothesis of a belief, for viewers (Localizer::sampleParticles).
struct ParticleSample {
  double x = 0.0, y = 0.0, theta = 0.0;  ///< world pose, m and rad
  double weight = 0.0;                   ///< normalised over the whole set
};

/// A localizer. Not thread-safe: one thread calls update(), or wrap it in LocalizationRunner.
class Localizer {
 public:
  virtual ~Localizer() = default;
  /// Feeds one robot state: the odometry pose (odometry frame) taken at `now_s`, the sonar
  /// readings (stamps on the same clock as now_s). Never throws; bounded time.
  virtual void update(const geometry::Pose2& odom_pose, const SonarArray& sonar, double now_s) = 0;
  /// World pose of the robot at the last update() = compose(correction(), last odom pose).
  virtual geometry::Pose2 estimate() const = 0;
  /// The world <- odom transform: world pose = compose(correction(), odom pose). Use it with a
  /// newer odometry pose between updates.
  virtual geometry::Pose2 correction() const = 0;
  /// Spread of the estimate.
  virtual Spread spread() const = 0;
  /// The estimate's health (OdometryOnly: always localized, it cannot know better).
  virtual Health health() const = 0;
  /// Re-initialises the belief around a world pose of the robot now (at the last odometry
  /// pose), with standard deviations std_x, std_y (m) and std_theta (rad), all >= 0. Returns
  /// false (and changes nothing) for a non-finite pose or a negative or non-finite std.
  virtual bool resetTo(const geometry::Pose2& robot_world, double std_x, double std_y,
                       double std_theta) = 0;
  /// Global localization: forgets the belief and spreads it over the map's free space; false
  /// when the localizer cannot (OdometryOnly).
  virtual bool resetGlobal() = 0;
  /// Relocalization sweep (docs/localization.md, "Relocalization sweep"): the readings of the
  /// robot turning on the spot from now on are gathered, and once it has turned far enough to
  /// have heard all round, the belief is searched for over a wide region with all of them at
  /// once; health().sweeping while gathering, health().sweeps counts the finished ones. False
  /// when the localizer cannot (OdometryOnly).
  virtual bool startSweep() { return false; }
  /// A thinned copy of the belief for viewers: up to @p capacity hypotheses, every k-th of the
  /// set so that the copy keeps the set's shape, written to @p out; returns how many (0 for a
  /// localizer without particles: OdometryOnly). Bounded time, allocates nothing.
  virtual std::size_t sampleParticles(ParticleSample* /*out*/, std::size_t /*capacity*/) const {
    return 0;
  }
  /// Number of measurement updates done (0 for OdometryOnly).
  virtual std::uint64_t filterUpdates() const = 0;
  /// "odometry" or "mcl".
  virtual std::string name() const = 0;
};

}  // namespace p3dx::localization
