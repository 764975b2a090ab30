#pragma once
/// @file
/// The physics core of the simulated P3-DX, usable without the robot interface (the ARCOS
/// emulator drives it with its own clock): true pose, limited velocities, encoders and the
/// firmware-style odometry, sequential sonar firing, physical contact and collision counting.
///
/// Contact is physical: a step that would bring the footprint closer than kContactSkin to
/// anything (wall, box, disc, person) is cut where it would (bisection of the step's arc), and
/// the wheels stop; the robot never overlaps anything. Touching (clearance <= kContactDistance)
/// presses the front or rear bumper by which half of the footprint touches; a cut motion is a
/// stall (the wheels pushing). People move first in each step and stop short of the robot. Time
/// advances on a fixed grid of `SimParams::step` from the power-up time, so a run is deterministic
/// for a seed whatever the pattern of advanceTo() calls; a command takes effect at the next step.

#include <array>
#include <random>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/sim/odometry_model.hpp"
#include "p3dx/sim/sim_params.hpp"
#include "p3dx/sim/world.hpp"

namespace p3dx::sim {

/// One odometry sample, as the robot reports it each cycle.
struct OdometrySample {
  double stamp_s = 0.0;       ///< time of the sample, s (same time base as advanceTo)
  geometry::Pose2 pose;       ///< odometry frame, (0, 0, 0) at power-up
  double v = 0.0;             ///< m/s measured by the encoders
  double omega = 0.0;         ///< rad/s measured by the encoders
  double left_travel = 0.0;   ///< m, accumulated encoder travel of the left wheel
  double right_travel = 0.0;  ///< m, accumulated encoder travel of the right wheel
};

/// A step is cut this far (m) short of contact.
inline constexpr double kContactSkin = 0.005;
/// Clearance (m) at or below which the robot touches something (bumper pressed).
inline constexpr double kContactDistance = 0.01;
/// Approach speed (m/s, along the contact normal) above which a contact is the robot's fault.
inline constexpr double kMovingContactSpeed = 0.05;

/// Bumpers and stall as the firmware reports them: latched over an odometry period (so a touch
/// between two samples is not lost), renewed with each odometry sample.
struct ContactFlags {
  bool bump_front = false;  ///< the front bumper touched something
  bool bump_rear = false;   ///< the rear bumper touched something
  bool stalled = false;     ///< the wheels pushed against something (a motion was cut)
};

/// The simulated robot in its world.
class SimRobot {
 public:
  /// Powers up at `start_time` (s) at params.initial_pose. The first odometry sample and the
  /// first sonar firing (the sequence's first) happen at start_time.
  /// @throws std::invalid_argument for invalid params (see validate()).
  SimRobot(World world, const SimParams& params, double start_time = 0.0);

  /// Sets the target velocities; the limits and accelerations apply from the next step.
  /// Real-time safe.
  void setCommand(const robot::VelocityCommand& command);
  /// Immediate stop (ESTOP): target and current velocities to zero.
  void emergencyStop();
  /// Replaces the limits (SETV, SETA, SETRA...).
  void setLimits(const VelocityLimits& limits) { params_.limits = limits; }

  /// Runs every whole step that ends at or before t (s). Real-time safe, no allocation.
  void advanceTo(double t);

  /// Time of the physics state, s (the last step boundary reached).
  double time() const { return start_time_ + steps_ * params_.step; }
  /// True pose in the world frame.
  const geometry::Pose2& truePose() const { return true_pose_; }
  /// Current (limited) velocities actually driven.
  const robot::VelocityCommand& trueVelocity() const { return velocity_; }
  /// The target velocities last set.
  const robot::VelocityCommand& command() const { return command_; }
  /// Latest odometry sample (updated every odometry_period).
  const OdometrySample& odometry() const { return odom_sample_; }
  /// The odometry pose mapped into the world by the initial true pose.
  geometry::Pose2 odometryInWorld() const;
  /// Latest reading of each front sonar, stamped with its firing time.
  const std::array<robot::SonarReading, robot::kNumFrontSonars>& sonar() const { return sonar_; }
  /// Total sonar firings so far (the n-th is sonar params().sonar.sequence[n mod its size]).
  long sonarFirings() const { return firings_; }
  /// Number of collision events (contact starting), not steps in contact.
  int collisions() const { return collisions_; }
  /// Collision events during which the robot moved towards what it touched faster than
  /// kMovingContactSpeed (the robot's fault, not a person walking into it).
  int collisionsMoving() const { return collisions_moving_; }
  /// Bumper and stall flags of the latest odometry period.
  const ContactFlags& contactFlags() const { return flags_sample_; }
  /// True while the footprint touches something.
  bool inContact() const { return in_contact_; }
  /// Smallest footprint clearance seen so far, m (capped at params.clearance_cap).
  double minClearance() const { return min_clearance_; }
  /// The world the robot lives in (for sonar queries at other poses, drawing).
  const World& world() const { return world_; }
  /// The parameters in force (limits as last set by setLimits()).
  const SimParams& params() const { return params_; }

 private:
  void step();
  void fireSonar();
  double clearance(const geometry::Pose2& pose, double cap) const;

  World world_;
  SimParams params_;
  double start_time_;
  long steps_ = 0;
  int odom_every_ = 10;
  int sonar_every_ = 4;
  std::mt19937_64 sonar_rng_;
  Odometer odometer_;
  geometry::Pose2 true_pose_;
  robot::VelocityCommand velocity_;
  robot::VelocityCommand command_;
  OdometrySample odom_sample_;
  std::array<robot::SonarReading, robot::kNumFrontSonars> sonar_{};
  long firings_ = 0;
  int collisions_ = 0;
  int collisions_moving_ = 0;
  bool in_contact_ = false;
  bool kidnapped_ = false;     // the kidnapping has happened
  bool event_moving_ = false;  // the current contact event counted as moving already
  double clearance_ = 0.0;     // at true_pose_ (capped at max(min_clearance_, kContactDistance))
  ContactFlags flags_now_;     // latched since the last odometry sample
  ContactFlags flags_sample_;
  double min_clearance_;
};

}  // namespace p3dx::sim
