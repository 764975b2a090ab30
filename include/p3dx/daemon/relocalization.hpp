#pragma once
/// @file
/// What the control loop does when the localization has lost the robot (docs/localization.md,
/// "Relocalization sweep"): rather than drive on a belief it cannot trust, it stops, turns on
/// the spot while the filter gathers the readings of a turn (Localizer::startSweep()) and
/// searches a wide region with all of them, then goes on from the new estimate (the loop
/// replans from there, or rejoins the reference at its nearest sample). A robot that cannot
/// turn safely, or that sweeps max_sweeps times in a row without being localized in between,
/// stops: the run ends with a fault. Pure decision logic: one step() per cycle, no I/O.

#include <cstdint>

#include "p3dx/localization/health.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/robot/velocity_command.hpp"

namespace p3dx::daemon {

/// `localization.relocalize` (MCL only). Off by default: see docs/localization.md for what it
/// does and does not do yet.
struct RelocalizeOptions {
  bool enabled = false;
  double lost_after_s = 0.5;       ///< s lost before the robot stops and sweeps
  double uncertain_after_s = 3.0;  ///< s not localized (uncertain or lost) before it does
  double turn_rate = 0.5;          ///< rad/s on the spot while sweeping
  /// m: an echo this near the robot's centre (the footprint's swing radius, 0.37 m for the
  /// P3-DX's rear corners, and a margin) forbids turning on the spot.
  double clearance = 0.45;
  double timeout_s = 40.0;  ///< s a sweep may take from the stop to the filter's answer
  /// Sweeps in a row (the filter not localized for localized_for_s in between) before the run
  /// ends: it found nothing it could trust.
  int max_sweeps = 3;
  double localized_for_s = 10.0;  ///< s localized that end a series of sweeps
  /// m driven after a sweep before the next: a sweep may leave several hypotheses (places that
  /// look alike), and driving on is what tells them apart.
  double drive_between = 3.0;
};

/// Checks the options. @throws std::invalid_argument naming the field and the value.
void validate(const RelocalizeOptions& options);

/// What the behaviour is doing.
enum class RelocalizePhase : std::int8_t {
  kIdle,      ///< the mission drives
  kStopping,  ///< commanded to stop, waiting for the robot to stand
  kTurning,   ///< turning on the spot while the filter sweeps
  kFailed,    ///< cannot find itself again: the run ends (why())
};

/// One cycle's decision.
struct RelocalizeOutput {
  /// The behaviour has the robot (kStopping, kTurning, kFailed): write `command`, skip the
  /// tracker and the avoidance step.
  bool active = false;
  robot::VelocityCommand command;
  bool request_sweep = false;  ///< ask the localization for a sweep now
  bool rejoin = false;         ///< a sweep finished this cycle: go on from the new estimate
  RelocalizePhase phase = RelocalizePhase::kIdle;
};

/// The behaviour. Not thread-safe (the loop thread owns it).
class Relocalization {
 public:
  /// @throws std::invalid_argument for bad options.
  explicit Relocalization(const RelocalizeOptions& options);

  /// One cycle: the localization's health now, the robot's report (measured speed, sonar) at
  /// the loop clock `now_s`.
  const RelocalizeOutput& step(const localization::Health& health, const robot::RobotState& state,
                               double now_s);

  /// Why it failed (kFailed), for the run's fault.
  const char* why() const { return why_; }
  /// Sweeps asked for so far.
  std::uint64_t sweeps() const { return sweeps_; }

 private:
  bool clearToTurn(const robot::RobotState& state, double now_s) const;
  void fail(const char* why);

  RelocalizeOptions o_;
  RelocalizeOutput out_;
  double lost_since_ = -1.0;    // first cycle of this lost stretch
  double unsure_since_ = -1.0;  // first cycle of this stretch not localized
  double localized_since_ = -1.0;
  double started_s_ = 0.0;           // when the behaviour took the robot
  std::uint64_t sweeps_before_ = 0;  // health.sweeps when the sweep was asked for
  double turn_sign_ = 1.0;
  int in_a_row_ = 0;
  bool swept_ = false;   // a sweep finished (drive_between applies)
  double driven_ = 0.0;  // m driven since the last sweep finished
  geometry::Pose2 last_odom_;
  bool have_odom_ = false;  // sweeps since the filter was last localized for a while
  std::uint64_t sweeps_ = 0;
  const char* why_ = "";
};

}  // namespace p3dx::daemon
