#include "support/waypoint_follower.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace p3dx::test_support {

WaypointFollower::WaypointFollower(std::vector<Eigen::Vector2d> waypoints, double cruise,
                                   double max_omega)
    : waypoints_(std::move(waypoints)), cruise_(cruise), max_omega_(max_omega) {}

WaypointFollower::Step WaypointFollower::step(const geometry::Pose2& pose, double& v,
                                              double& omega) {
  const Eigen::Vector2d to = waypoints_[target_] - Eigen::Vector2d(pose.x, pose.y);
  const bool last = target_ + 1 == waypoints_.size();
  if (to.norm() < (last ? 0.05 : 0.3)) {
    if (last) return Step::kArrived;
    ++target_;
    return Step::kNextWaypoint;
  }
  const double e = geometry::wrapAngle(std::atan2(to.y(), to.x()) - pose.theta);
  const double c = std::max(0.0, std::cos(e));
  v = cruise_ * c * c * c;
  if (last) v = std::min(v, 0.5 * to.norm());
  omega = std::clamp(1.5 * e, -max_omega_, max_omega_);
  return Step::kDrive;
}

}  // namespace p3dx::test_support
