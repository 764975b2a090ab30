#pragma once
/// @file
/// The per-cycle decision of the daemon: from the robot's world pose and sonar to a velocity
/// command, following a reference trajectory into its goal. It composes the control module's
/// pure functions (windowed nearest point, tracking law, odometry handling, sonar reactions,
/// posture regulation, limits) and keeps the only state they need between cycles.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "p3dx/control/limits.hpp"
#include "p3dx/control/nearest_point.hpp"
#include "p3dx/control/posture_regulation.hpp"
#include "p3dx/control/sonar_reaction.hpp"
#include "p3dx/control/tracking_law.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::control {

/// What the tracker is told (the `control` section of the daemon's configuration, without the
/// loop's own keys).
struct TrackerParams {
  double v_ref = 0.3;              ///< cruise speed, m/s (also the planner's speed)
  TrackingLawParams law;           ///< b, xi, form, K1, error caps, turn handling
  NearestPointParams search;       ///< the forward search window
  VelocityLimits limits;           ///< v, omega and their accelerations
  PostureParams posture;           ///< the regulator into the goal
  bool posture_regulation = true;  ///< regulate into the goal after the last sample
  double goal_tolerance = 0.15;    ///< m: the run succeeds within this of the last waypoint
  double stop_tolerance = 0.05;    ///< m: the regulator stops here at once
  double settle_time = 3.0;        ///< s inside goal_tolerance before the run ends anyway
  double end_decel = 0.25;         ///< m/s^2: speed ramp into the last sample
  double v_min = 0.05;             ///< m/s: the ramp never goes below this
  double pivot_min_angle = 0.1;    ///< rad: smaller turns on the spot are driven through
  double pivot_tolerance = 0.05;   ///< rad: a turn on the spot ends within this of its heading
  double pivot_gain = 2.0;         ///< 1/s: omega = gain * heading error while pivoting
};

/// How the tracker uses the sonars (table 1 of sonar_reaction.hpp; distances in mm).
struct SonarReactionParams {
  bool enabled = true;
  SonarParams params;    ///< levels (mm), v factors, turn-away gain
  double max_age = 0.5;  ///< s: older readings count as no echo
};

/// Where the tracker is in the run.
enum class TrackPhase {
  kTracking,    ///< following the reference
  kPivoting,    ///< stopped on a corner of the reference, turning on the spot to its new heading
  kRegulating,  ///< past the last sample, regulating into the goal
  kDone,        ///< within the goal tolerance: the command is zero
};

/// Everything the tracker decided in one cycle (also what telemetry shows).
struct TrackOutput {
  robot::VelocityCommand command;  ///< after every reaction and limit
  TrackPhase phase = TrackPhase::kTracking;
  std::size_t ref_index = 0;                   ///< nearest reference sample
  trajectory::Sample ref;                      ///< that sample
  double e_x = 0.0, e_y = 0.0, e_theta = 0.0;  ///< robot-frame errors (before the caps)
  double v_ref = 0.0;                          ///< after the sonar and turn reductions, m/s
  double omega_ref = 0.0;                      ///< rad/s
  int danger_level = 0;                        ///< 0, 1, 2
  std::array<std::int8_t, robot::kNumFrontSonars> danger{};  ///< per sonar
  double sonar_adjust = 0.0;   ///< rad/s added to omega (the turn-away correction)
  double goal_distance = 0.0;  ///< m, pose to the goal
  double progress = 0.0;       ///< arc length of the nearest sample / total, 0..1
};

/// The tracker. Construction validates; step() is real-time safe (no allocation, no throw).
///
/// Corners: the planner turns on the spot at a polyline vertex (a run of samples at one position
/// whose heading changes). A nearest-point search cannot walk through such a run (every sample
/// is equally near), so the tracker ramps the speed down into the vertex, stops there, turns to
/// the heading at the end of the run (kPivoting), and tracks on from the run's last sample.
class Tracker {
 public:
  /// @param reference at least two samples, in the world frame.
  /// @param goal the last waypoint (world, m).
  /// @param period_s the loop period (for the acceleration limits).
  /// @throws std::invalid_argument for a reference with fewer than two samples.
  Tracker(const trajectory::Trajectory& reference, const Eigen::Vector2d& goal,
          const TrackerParams& control, const SonarReactionParams& sonar, double period_s);

  /// One cycle: `pose` the world pose the controller trusts; `state` the robot's report (sonar,
  /// measured velocities); `now_s` the loop clock (for the sonar ages).
  TrackOutput step(const geometry::Pose2& pose, const robot::RobotState& state, double now_s);

  /// Rejoins the reference after the pose jumped (the localization found the robot elsewhere):
  /// the search restarts from the nearest sample of the whole reference (of those within 0.5 m
  /// of the nearest, the one nearest in arc length to the last), tracking from there.
  void rejoin(const geometry::Pose2& pose);

  /// Tells the tracker the command really sent (e.g. a safe stop), for the acceleration limits.
  void setLastCommand(const robot::VelocityCommand& command) { last_command_ = command; }

  const trajectory::Trajectory& reference() const { return reference_; }

 private:
  // The pieces of step(): the nearest sample (and entering / leaving a corner), the sonar
  // reactions, the phase transitions, and the desired command of each moving phase.
  void locate(const geometry::Pose2& pose, TrackOutput& out);
  SonarReaction react(const robot::RobotState& state, double now_s, TrackOutput& out) const;
  void advancePhase(double now_s, const TrackOutput& out);
  Twist pivot(const geometry::Pose2& pose, TrackOutput& out) const;
  Twist regulate(const geometry::Pose2& pose, const SonarReaction& reaction,
                 TrackOutput& out) const;
  Twist track(const geometry::Pose2& pose, const SonarReaction& reaction, TrackOutput& out) const;

  const trajectory::Trajectory& reference_;
  Eigen::Vector2d goal_;
  TrackerParams control_;
  SonarReactionParams sonar_;
  double period_s_;
  double total_length_ = 0.0;
  std::vector<std::size_t> next_pivot_;  // first turn-on-the-spot run at or after each sample
  std::vector<std::size_t> pivot_end_;   // last sample of the run starting at each sample
  std::size_t pivot_to_ = 0;             // while kPivoting: the run's last sample
  double pivot_left_ = 0.0;              // while kPivoting: the turn still to do, signed, rad
  double pivot_heading_ = 0.0;           // the heading pivot_left_ was last counted from
  NearestPointState search_;
  TrackPhase phase_ = TrackPhase::kTracking;
  double regulating_since_ = 0.0;
  robot::VelocityCommand last_command_;
};

}  // namespace p3dx::control
