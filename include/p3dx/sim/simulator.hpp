#pragma once
/// @file
/// `driver: sim`: the simulated P3-DX behind the robot interface. On every read() and write()
/// the physics first advances to clock.now() (in SimParams::step steps), so the same code runs
/// in real time on a SteadyClock and fast and deterministically on a ManualClock.

#include <memory>
#include <optional>
#include <string>

#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/sim/sim_params.hpp"
#include "p3dx/sim/sim_robot.hpp"

namespace p3dx::sim {

/// What the simulator knows and a real robot does not: for the run summary.
struct SimTruth {
  double time_s = 0.0;             ///< time of the physics state (clock time)
  geometry::Pose2 true_pose;       ///< world frame
  geometry::Pose2 odometry_world;  ///< odometry pose mapped into the world by the initial pose
  double odometry_drift_m = 0.0;   ///< |true - odometry_world| (position)
  int collisions = 0;              ///< collision events
  int collisions_moving = 0;       ///< collision events with the robot moving into the contact
  bool in_contact = false;         ///< touching something now
  double min_clearance_m = 0.0;    ///< smallest footprint clearance so far (capped)
};

/// The simulator as a robot. Not thread-safe: the control loop owns it.
class Simulator final : public robot::RobotInterface {
 public:
  /// @param clock must outlive the simulator. @throws std::invalid_argument for invalid
  /// params (validate()).
  Simulator(map::OccupancyGrid grid, const SimParams& params, const robot::Clock& clock);

  /// Builds the world (distance transform). kError (never throws) when the world is invalid.
  robot::Status configure() override;
  /// Powers the robot up at clock.now(): odometry (0, 0, 0), first sonar firing.
  robot::Status activate() override;
  /// Advances to clock.now(); the latest odometry sample and sonar readings (stamps in clock
  /// time). kNotReady before activate(). Never throws.
  robot::Status read(robot::RobotState& state) override;
  /// Advances to clock.now(), then sets the target velocities (acceleration limits apply).
  /// kNotReady before activate(). Never throws.
  robot::Status write(const robot::VelocityCommand& command) override;
  /// Advances to clock.now() and stops the robot at once.
  robot::Status deactivate() override;
  /// "sim".
  std::string name() const override { return "sim"; }

  /// Advances the physics to clock.now() (read/write do it themselves).
  void update();
  /// True pose in the world (as of the last read/write/update); initial pose before activate.
  geometry::Pose2 truePose() const;
  /// Collision events so far.
  int collisions() const;
  /// Collision events so far with the robot moving towards what it touched.
  int collisionsMoving() const;
  /// Smallest footprint clearance so far, m.
  double minClearance() const;
  /// Everything above at once.
  SimTruth truth() const;
  /// The physics core (nullptr before activate()).
  const SimRobot* robot() const { return robot_.get(); }
  /// The world: map, obstacles, people (nullptr before activate(); activate() hands it to the
  /// physics core).
  const World* world() const { return robot_ ? &robot_->world() : nullptr; }
  /// Last error of configure()/activate(), empty when none.
  std::string lastError() const override { return error_; }

 private:
  std::optional<map::OccupancyGrid> grid_;
  SimParams params_;
  const robot::Clock& clock_;
  std::unique_ptr<World> world_;
  std::unique_ptr<SimRobot> robot_;
  std::string error_;
};

}  // namespace p3dx::sim
