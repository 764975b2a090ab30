#pragma once
/// @file
/// Dead reckoning: world = initial ⊕ odom. The baseline the particle filter replaces.

#include "p3dx/localization/localizer.hpp"

namespace p3dx::localization {

/// The identity localizer: the correction is the configured initial pose, forever.
class OdometryOnly final : public Localizer {
 public:
  /// `initial_world`: the world pose of the odometry frame's origin (the robot's world pose at
  /// power-up, when its odometry reads (0, 0, 0)).
  explicit OdometryOnly(const geometry::Pose2& initial_world) : initial_(initial_world) {}

  void update(const geometry::Pose2& odom_pose, const SonarArray& sonar, double now_s) override;
  geometry::Pose2 estimate() const override { return geometry::compose(initial_, odom_); }
  geometry::Pose2 correction() const override { return initial_; }
  Spread spread() const override { return {}; }
  Health health() const override { return health_; }
  /// The correction becomes the one that puts the robot at `robot_world` now (stds ignored).
  bool resetTo(const geometry::Pose2& robot_world, double std_x, double std_y,
               double std_theta) override;
  bool resetGlobal() override { return false; }
  std::uint64_t filterUpdates() const override { return 0; }
  std::string name() const override { return "odometry"; }

 private:
  geometry::Pose2 initial_;
  geometry::Pose2 odom_;
  Health health_;
};

}  // namespace p3dx::localization
