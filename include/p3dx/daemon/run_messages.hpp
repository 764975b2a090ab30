#pragma once
/// @file
/// The telemetry messages of a daemon run, built from what the loop and the wiring know:
/// P3DX_STATE and P3DX_SONAR every cycle, P3DX_STATUS on a schedule and on every mode change,
/// P3DX_PLAN at the start (and on request). Pure functions, plus the status schedule.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "p3dx/control/tracker.hpp"
#include "p3dx/daemon/loop_stats.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::localization {
struct LocalizationSnapshot;
struct ParticleCloud;
}  // namespace p3dx::localization

namespace p3dx::daemon {

class AvoidanceStep;

/// Loop-clock seconds as the messages' utime (microseconds).
std::int64_t toUtime(double t_s);

/// One cycle's state. `truth` (the simulator's true pose) and `estimate` (the localization's
/// latest snapshot) may be null: the message then says it has none. `speed_scale`: the factor
/// the loop applied to the command for the estimate's confidence.
p3dx::state_t makeState(double now_s, const robot::RobotState& state,
                        const geometry::Pose2& odom_world, const geometry::Pose2& pose,
                        const geometry::Pose2* truth,
                        const localization::LocalizationSnapshot* estimate,
                        const control::TrackOutput& out, double speed_scale);

/// One cycle's sonar readings (stamps -1 for never) and the reaction levels.
p3dx::sonar_t makeSonar(double now_s, const robot::RobotState& state,
                        const control::TrackOutput& out);

/// What P3DX_STATUS reports beyond the loop's timing.
struct StatusFields {
  std::int8_t mode = p3dx::status_t::MODE_TRACKING;
  const char* fault = "";  ///< "" when none
  double progress = 0.0;   ///< 0..1 along the reference
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t telemetry_errors = 0;
};

/// The loop's status: its mode and fault, progress, timing figures, telemetry counters.
p3dx::status_t makeStatus(double now_s, const StatusFields& fields, const LoopFigures& loop);

/// The answer to @p cmd from the daemon named @p robot: a reply_t (utime: the wall clock).
p3dx::reply_t makeReply(const std::string& robot, const p3dx::command_t& cmd, std::int8_t result,
                        const std::string& reason);

/// The reference and the waypoints (empty for a trajectory file) as P3DX_PLAN.
p3dx::plan_t makePlan(const trajectory::Trajectory& reference,
                      const std::vector<Eigen::Vector2d>& waypoints, std::int64_t utime);

/// The avoidance step's state after its last step() at `now_s`: its mode, the stop zone (the
/// pose, the footprint, the command it checked, its returns), the local layer's marked cells,
/// the detour followed. Allocates (the arrays): built at a low rate.
p3dx::avoidance_t makeAvoidance(double now_s, const AvoidanceStep& step);

/// The schedule key of the step's state (StatusSchedule's mode): a new P3DX_AVOIDANCE is due
/// at once when it changes (the mode or the detour), not for the stop zone's state alone (it may
/// change every cycle). Cheap: no message is built.
std::int8_t avoidanceKey(const AvoidanceStep& step);

/// When P3DX_STATUS is due: every `period_s` on a fixed schedule (re-based when the loop fell
/// behind, never bunched) and at once on a mode change.
class StatusSchedule {
 public:
  StatusSchedule(double start_s, double period_s) : next_s_(start_s), period_s_(period_s) {}
  /// Due now for a loop in `mode`?
  bool due(double now_s, std::int8_t mode) const {
    return mode != published_mode_ || now_s >= next_s_ - 1e-6;
  }
  /// A status for `mode` was sent at `now_s`.
  void sent(double now_s, std::int8_t mode) {
    published_mode_ = mode;
    next_s_ += period_s_;
    if (next_s_ <= now_s) next_s_ = now_s + period_s_;
  }

 private:
  double next_s_;
  double period_s_;
  std::int8_t published_mode_ = -1;
};

class GroundTruth;

/// The thinned belief as published on P3DX_PARTICLES (utime on the loop's clock, as the state).
p3dx::particles_t makeParticles(const localization::ParticleCloud& cloud);

/// Offers P3DX_SIM_TRUTH (GroundTruth::simTruth) to @p telemetry when @p schedule says it is
/// due; nothing without a @p truth. Allocates when due: a low rate.
void offerSimTruth(telemetry::TelemetryWorker& telemetry, const GroundTruth* truth, double now_s,
                   StatusSchedule& schedule);

}  // namespace p3dx::daemon
