#pragma once
/// @file
/// The emulator's world from the project's simulator physics (p3dx::sim::SimRobot): the same
/// map, obstacles, odometry error and sonar model as `driver: sim`, so a lap can be driven
/// through the emulator. Library target p3dx::arcos_sim (arcos_emulator + sim), kept apart so the
/// driver and the emulator do not depend on the simulator.

#include <cstdint>
#include <memory>
#include <random>

#include "p3dx/arcos/emu_world.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/sim/sim_params.hpp"
#include "p3dx/sim/sim_robot.hpp"

namespace p3dx::arcos {

/// EmuWorld backed by sim::SimRobot. The emulator applies the ARCOS acceleration limits, so
/// the SimRobot runs with sim::unlimited() limits and follows the limited velocities exactly.
class SimCoreWorld final : public EmuWorld {
 public:
  /// `params.initial_pose` is the true start pose in the map. The odometry period is forced to
  /// the physics step (the emulator samples odometry at its own SIP cycle).
  /// @throws std::invalid_argument for invalid params or world.
  SimCoreWorld(map::OccupancyGrid grid, sim::SimParams params);
  void step(double v, double omega, double dt) override;
  geometry::Pose2 truePose() const override { return robot_->truePose(); }
  geometry::Pose2 odometry() const override { return robot_->odometry().pose; }
  double sonarRange(int i) const override;
  /// The simulator's bumper and stall flags of the last physics step.
  EmuContact contact() const override;
  /// The physics core (collisions, clearance) for summaries.
  const sim::SimRobot& core() const { return *robot_; }

 private:
  std::unique_ptr<sim::SimRobot> robot_;
  double t_ = 0.0;
  mutable std::mt19937_64 sonar_rng_;
};

}  // namespace p3dx::arcos
