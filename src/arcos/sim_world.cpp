#include "p3dx/arcos/sim_world.hpp"

#include "p3dx/sim/kinematics.hpp"
#include "p3dx/sim/sonar_model.hpp"

namespace p3dx::arcos {

SimCoreWorld::SimCoreWorld(map::OccupancyGrid grid, sim::SimParams params)
    : sonar_rng_(params.seed ^ 0x5A5A5A5Aull) {
  params.limits = sim::unlimited();
  params.odometry_period = params.step;
  sim::World world(std::move(grid), params.boxes, params.discs, params.people,
                   params.unknown_is_obstacle);
  robot_ = std::make_unique<sim::SimRobot>(std::move(world), params, 0.0);
}

void SimCoreWorld::step(double v, double omega, double dt) {
  robot_->setCommand({v, omega});
  t_ += dt;
  robot_->advanceTo(t_);
}

EmuContact SimCoreWorld::contact() const {
  // The odometry period is the physics step: the flags latched over the last step.
  const sim::ContactFlags& f = robot_->contactFlags();
  return {f.bump_front, f.bump_rear, f.stalled};
}

double SimCoreWorld::sonarRange(int i) const {
  if (i < 0 || i >= robot::kNumFrontSonars) return robot::kSonarMaxRange;
  return sim::sonarRangeNoisy(robot_->world(), robot_->truePose(), robot::kFrontSonarMounts[i],
                              robot_->params().sonar, sonar_rng_);
}

}  // namespace p3dx::arcos
