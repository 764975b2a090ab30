#include "p3dx/daemon/avoidance_step.hpp"

namespace p3dx::daemon {

AvoidanceStep::AvoidanceStep(const avoidance::AvoidanceParams& params,
                             const map::OccupancyGrid& grid, const map::ConfigSpaceParams& cspace)
    : map_(grid, cspace), guard_(params, &map_) {}

const avoidance::GuardOutput& AvoidanceStep::step(const geometry::Pose2& pose,
                                                  const robot::RobotState& state, double now_s,
                                                  const robot::VelocityCommand& desired) {
  out_ = guard_.step(pose, state, now_s, desired);
  return out_;
}

}  // namespace p3dx::daemon
