#include "p3dx/sim/simulator.hpp"

#include <cmath>
#include <exception>

namespace p3dx::sim {

Simulator::Simulator(map::OccupancyGrid grid, const SimParams& params, const robot::Clock& clock)
    : grid_(std::move(grid)), params_(params), clock_(clock) {
  validate(params_);
}

robot::Status Simulator::configure() {
  if (world_ || robot_) return robot::Status::kOk;
  try {
    world_ = std::make_unique<World>(std::move(*grid_), params_.boxes, params_.discs,
                                     params_.people, params_.unknown_is_obstacle);
    grid_.reset();
  } catch (const std::exception& e) {
    error_ = e.what();
    return robot::Status::kError;
  }
  return robot::Status::kOk;
}

robot::Status Simulator::activate() {
  if (robot_) return robot::Status::kOk;
  if (!world_ && configure() != robot::Status::kOk) return robot::Status::kError;
  try {
    robot_ = std::make_unique<SimRobot>(std::move(*world_), params_, clock_.now());
    world_.reset();
  } catch (const std::exception& e) {
    error_ = e.what();
    return robot::Status::kError;
  }
  return robot::Status::kOk;
}

void Simulator::update() {
  if (robot_) robot_->advanceTo(clock_.now());
}

robot::Status Simulator::read(robot::RobotState& state) {
  if (!robot_) return robot::Status::kNotReady;
  update();
  const OdometrySample& odom = robot_->odometry();
  state.stamp_s = odom.stamp_s;
  state.odom = odom.pose;
  state.v = odom.v;
  state.omega = odom.omega;
  state.sonar = robot_->sonar();
  state.motors_enabled = true;
  state.stop_button = false;
  const ContactFlags& flags = robot_->contactFlags();
  state.stalled = flags.stalled;
  state.bump_front = flags.bump_front;
  state.bump_rear = flags.bump_rear;
  state.bumped = flags.bump_front || flags.bump_rear;
  return robot::Status::kOk;
}

robot::Status Simulator::write(const robot::VelocityCommand& command) {
  if (!robot_) return robot::Status::kNotReady;
  update();
  if (!std::isfinite(command.v) || !std::isfinite(command.omega)) {
    robot_->setCommand({});
    return robot::Status::kError;
  }
  robot_->setCommand(command);
  return robot::Status::kOk;
}

robot::Status Simulator::deactivate() {
  if (!robot_) return robot::Status::kOk;
  update();
  robot_->emergencyStop();
  return robot::Status::kOk;
}

geometry::Pose2 Simulator::truePose() const {
  return robot_ ? robot_->truePose() : params_.initial_pose;
}

int Simulator::collisions() const {
  return robot_ ? robot_->collisions() : 0;
}

int Simulator::collisionsMoving() const {
  return robot_ ? robot_->collisionsMoving() : 0;
}

double Simulator::minClearance() const {
  return robot_ ? robot_->minClearance() : params_.clearance_cap;
}

SimTruth Simulator::truth() const {
  SimTruth t;
  if (!robot_) {
    t.true_pose = params_.initial_pose;
    t.odometry_world = params_.initial_pose;
    t.min_clearance_m = params_.clearance_cap;
    return t;
  }
  t.time_s = robot_->time();
  t.true_pose = robot_->truePose();
  t.odometry_world = robot_->odometryInWorld();
  t.odometry_drift_m = geometry::distance(t.true_pose, t.odometry_world);
  t.collisions = robot_->collisions();
  t.collisions_moving = robot_->collisionsMoving();
  t.in_contact = robot_->inContact();
  t.min_clearance_m = robot_->minClearance();
  return t;
}

}  // namespace p3dx::sim
