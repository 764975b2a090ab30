#pragma once
/// @file
/// The result of one daemon run: written as JSON (`--summary FILE`) and as a short human
/// summary on stderr; and RunFigures, which the loop accumulates the run's figures in.

#include <cstdint>
#include <string>

#include "p3dx/daemon/loop_stats.hpp"
#include "p3dx/geometry/pose2.hpp"

namespace p3dx::control {
struct TrackOutput;
}
namespace p3dx::localization {
struct Health;
}

namespace p3dx::daemon {

/// How a run ended.
enum class RunOutcome {
  kGoalReached,  ///< within the goal tolerance of the last waypoint
  /// The goal reached, but the robot drove into something on the way (collisions_moving > 0):
  /// not a success.
  kGoalReachedWithCollisions,
  kBlocked,     ///< no way to the goal (every way round is shut); stopped safely
  kStopped,     ///< asked to stop (SIGINT / SIGTERM)
  kNoProgress,  ///< no progress for control.no_progress_timeout
  kFault,       ///< link lost, robot fault, bad start
};

/// "goal_reached", "goal_reached_with_collisions", "blocked", "stopped", "no_progress", "fault".
const char* outcomeName(RunOutcome outcome);

/// Figures of one run. Distances in m, times in s. "true" figures need the simulator's truth;
/// without it (a real robot) they are negative (-1: unknown).
struct RunSummary {
  RunOutcome outcome = RunOutcome::kFault;
  std::string fault;  ///< why it failed (empty on success)
  bool goal_reached = false;
  double final_error_m = -1.0;      ///< true pose to the last waypoint
  double final_pose_error_m = 0.0;  ///< controller's pose to the last waypoint
  double odometry_drift_m = -1.0;   ///< true vs odometry (world) pose at the end
  double estimate_rms_m = -1.0;     ///< true vs controller pose, RMS over the run
  double estimate_max_m = -1.0;
  double rms_cross_track_m = 0.0;  ///< after the first convergence
  double max_cross_track_m = 0.0;
  std::uint64_t collisions = 0;         ///< every contact (simulator truth)
  std::uint64_t collisions_moving = 0;  ///< contacts with the robot moving into them (its fault)
  std::uint64_t replans = 0;            ///< new plans around a blocked way
  std::uint64_t detours = 0;            ///< local detours driven
  std::uint64_t give_ways = 0;          ///< of which give-ways (to a pocket, waited, on)
  double wait_s = 0.0;                  ///< time stopped waiting for the way to clear, s
  std::uint64_t bumps = 0;              ///< bumper events handled
  double min_clearance_m = -1.0;
  double duration_s = 0.0;               ///< loop clock (simulated time when fast)
  std::uint64_t missions = 0;            ///< serving: missions started (0: a single run)
  std::uint64_t missions_succeeded = 0;  ///< serving: of which reached their goal
  std::uint64_t commands_accepted = 0;   ///< commands acted on
  std::uint64_t commands_rejected = 0;   ///< commands refused (docs/service.md)
  std::uint64_t commands_malformed = 0;  ///< command datagrams that were not a command_t
  /// The ARCOS link's receiver (0 for the simulator): checksum failures, framing lost and
  /// found again, bytes skipped meanwhile, sessions lost.
  std::uint64_t link_checksum_errors = 0;
  std::uint64_t link_resyncs = 0;
  std::uint64_t link_bytes_skipped = 0;
  std::uint64_t link_losses = 0;
  double distance_m = 0.0;  ///< driven (odometry)
  double progress = 0.0;    ///< fraction of the reference's arc length covered
  std::string localization = "odometry";
  /// The estimate's health (localization mcl; docs/localization.md, "Health and recovery"):
  /// its confidence at the end, the loop time spent uncertain and lost, the distance driven
  /// meanwhile, the lowest w_fast / w_slow, recovery particles injected, resets.
  std::string confidence = "localized";
  double uncertain_s = 0.0;
  double lost_s = 0.0;
  double not_localized_m = 0.0;
  double min_likelihood_ratio = 1.0;
  std::uint64_t recovery_particles = 0;
  std::uint64_t localization_resets = 0;
  std::uint64_t relocalization_sweeps = 0;  ///< times the loop stopped and swept (lost)
  /// Path checks (docs/localization.md, "Path check"), those that re-initialised the belief,
  /// and the largest margin by which an alternative beat the belief (0 before the first).
  std::uint64_t path_checks = 0;
  std::uint64_t path_relocalizations = 0;
  double max_path_margin = 0.0;
  /// Path checks whose result the localizer had to wait for at the update due to apply it, and
  /// the longest wait (s, wall time): timing figures, which vary from run to run.
  std::uint64_t path_check_waits = 0;
  double path_check_max_wait_s = 0.0;
  std::string driver = "sim";
  std::string sonar_sequence;  ///< the front sonars' firing order (`robot.sonar_sequence`)
  std::uint64_t telemetry_dropped = 0;
  std::string record_error;  ///< why the --record log could not be written (empty: written)
  std::uint64_t sonar_level1_cycles = 0;
  std::uint64_t sonar_level2_cycles = 0;
  bool realtime_scheduling = false;  ///< the control thread ran under SCHED_FIFO
  long timer_slack_ns = -1;          ///< the control thread's timer slack, ns (-1: unknown)
  int wake_spin_us = 0;              ///< spun on the clock before each deadline, us (real time)
  bool memory_locked = false;        ///< mlockall held while the loop ran
  int cpu = -1;                      ///< the CPU the control thread was pinned to; -1: none
  LoopFigures loop;
};

/// True for the outcomes that are a success (the goal reached cleanly, or a requested stop).
bool isSuccess(RunOutcome outcome);

/// The run's figures as the loop accumulates them, cycle by cycle (real-time safe: no
/// allocation). Cross-track figures count from the first cycle with |e_y| below the convergence
/// threshold, on tracking cycles only; with the simulator's truth they measure the true pose
/// against the reference sample's line, and the estimate error is the true vs controller pose.
class RunFigures {
 public:
  /// @param convergence_e_y m: the cross-track figures count after |e_y| first drops below.
  explicit RunFigures(double convergence_e_y) : convergence_e_y_(convergence_e_y) {}

  /// A new odometry pose: adds the distance driven since the previous one.
  void addOdometry(const geometry::Pose2& odom);
  /// One tracked cycle: the tracker's output, the controller's pose, the true pose (or null).
  void addCycle(const control::TrackOutput& out, const geometry::Pose2& pose,
                const geometry::Pose2* truth);
  /// One cycle's localization health, `dt` s long (the loop period): the time and the distance
  /// driven (the last addOdometry step) while uncertain or lost, the lowest ratio, the last
  /// counters.
  void addHealth(const localization::Health& health, double dt);
  /// Writes distance_m, the sonar cycles, the cross-track figures and (`with_truth`) the
  /// estimate figures into `summary`; with health added, the localization health figures.
  void fill(RunSummary& summary, bool with_truth) const;

 private:
  double convergence_e_y_;
  bool converged_ = false;
  bool have_odom_ = false;
  geometry::Pose2 last_odom_;
  double distance_m_ = 0.0;
  double last_step_m_ = 0.0;
  bool have_health_ = false;
  int confidence_ = 0;  // localization::Confidence of the last cycle
  double uncertain_s_ = 0.0, lost_s_ = 0.0, not_localized_m_ = 0.0, min_ratio_ = 1.0;
  std::uint64_t recovery_particles_ = 0, resets_ = 0, path_checks_ = 0, path_relocalizations_ = 0;
  double max_path_margin_ = -1e300;
  std::uint64_t path_check_waits_ = 0;
  double path_check_max_wait_s_ = 0.0;
  std::uint64_t sonar_level1_cycles_ = 0;
  std::uint64_t sonar_level2_cycles_ = 0;
  double ct_sq_ = 0.0, ct_max_ = 0.0;
  std::uint64_t ct_n_ = 0;
  double est_sq_ = 0.0, est_max_ = 0.0;
  std::uint64_t est_n_ = 0;
};

/// The summary as a JSON object (one line per key, stable key order).
std::string toJson(const RunSummary& summary);
/// A few lines for a human.
std::string toHuman(const RunSummary& summary);

}  // namespace p3dx::daemon
