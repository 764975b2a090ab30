#include "p3dx/localization/odometry_only.hpp"

#include <cmath>

namespace p3dx::localization {

void OdometryOnly::update(const geometry::Pose2& odom_pose, const SonarArray& /*sonar*/,
                          double /*now_s*/) {
  odom_ = odom_pose;
}

bool OdometryOnly::resetTo(const geometry::Pose2& robot_world, double std_x, double std_y,
                           double std_theta) {
  if (!validReset(robot_world, std_x, std_y, std_theta)) return false;
  initial_ = geometry::compose(robot_world, geometry::inverse(odom_));
  ++health_.resets;
  return true;
}

}  // namespace p3dx::localization
