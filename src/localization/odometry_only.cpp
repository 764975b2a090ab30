#include "p3dx/localization/odometry_only.hpp"

namespace p3dx::localization {

void OdometryOnly::update(const geometry::Pose2& odom_pose, const SonarArray& /*sonar*/,
                          double /*now_s*/) {
  odom_ = odom_pose;
}

}  // namespace p3dx::localization
