#pragma once
/// @file
/// The fixed-rate control loop. It owns the robot while it runs (one thread: the caller's),
/// wakes on absolute deadlines of a robot::Clock, and each cycle reads the robot, maps its
/// odometry into the world (through the initial pose or the localization estimate), asks the
/// control::Tracker for a command, lets the avoidance step (avoidance_step.hpp) have the last
/// word on it, writes it, and hands telemetry snapshots to the telemetry
/// thread without waiting. It never throws and never logs: what happened is in its RunSummary.
/// Its pieces: robot_fault.hpp (which reports end a run), progress_watchdog.hpp,
/// run_messages.hpp (the telemetry), RunFigures (run_summary.hpp), LoopStats (timing).

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>

#include <Eigen/Core>

#include "p3dx/control/tracker.hpp"
#include "p3dx/daemon/loop_stats.hpp"
#include "p3dx/daemon/relocalization.hpp"
#include "p3dx/daemon/run_summary.hpp"
#include "p3dx/geometry/pose2.hpp"
#include "p3dx/localization/health.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::localization {
class LocalizationRunner;
}
namespace p3dx::telemetry {
class TelemetryWorker;
}

namespace p3dx::daemon {

class AvoidanceStep;

/// What only a simulator knows. Called from the loop thread only, between read() and write().
class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  /// True world pose of the robot now.
  virtual geometry::Pose2 truePose() const = 0;
  /// Collisions (contacts begun) so far.
  virtual std::uint64_t collisions() const = 0;
  /// Collisions with the robot moving towards what it touched.
  virtual std::uint64_t collisionsMoving() const = 0;
  /// Smallest footprint clearance seen so far, m.
  virtual double minClearance() const = 0;
  /// SIMULATION TRUTH for viewers: where the people are now and the obstacles not in the map,
  /// stamped @p now_s; false when there is no such world. Allocates (the arrays): built at a
  /// low rate (LoopOptions::sim_truth_period_s), never read back by the daemon.
  virtual bool simTruth(double /*now_s*/, p3dx::sim_truth_t& /*out*/) const { return false; }
};

/// A new belief "the robot is here now" (the service's set_pose), applied between cycles.
struct PoseReset {
  bool global = false;     ///< no pose: global localization (MCL only)
  geometry::Pose2 pose;    ///< world pose of the robot now
  double std_xy = 0.0;     ///< m, spread of the new belief (MCL only)
  double std_theta = 0.0;  ///< rad
};

/// Applies @p reset: handed to the localization when there is one (applied on its own thread
/// before its next update); with odometry alone, @p odom_origin (world pose of the odometry
/// frame) is moved so that @p odom is at the reset's pose. True when @p odom_origin moved.
bool applyPoseReset(const PoseReset& reset, localization::LocalizationRunner* localization,
                    const geometry::Pose2& odom, geometry::Pose2& odom_origin);

/// Requests from outside the run (the service's commands), polled once a cycle on the loop
/// thread. Implementations only read atomics or take a mailbox; they never block.
class LoopRequests {
 public:
  virtual ~LoopRequests() = default;
  /// Hold the robot still, keep the run (resume goes on from where it is).
  virtual bool paused() const = 0;
  /// End the run now (cancel, or a new goal that replaces this one); the reason, or nullptr.
  virtual const char* cancelled() const = 0;
  /// A pose reset waiting to be applied; taking it empties the mailbox.
  virtual std::optional<PoseReset> takePoseReset() = 0;
  /// Odometry only: a pose reset moved the odometry frame to @p odom_origin (world).
  virtual void originMoved(const geometry::Pose2& /*odom_origin*/) {}
  /// Adds the requester's own fields (commands, mission id) to a status about to be offered.
  virtual void annotate(p3dx::status_t& /*status*/) const {}
};

/// What the loop is wired to. References must outlive run(); optional parts may be null.
struct LoopWiring {
  robot::RobotInterface* robot = nullptr;                    ///< required; activated already
  robot::Clock* clock = nullptr;                             ///< required
  const trajectory::Trajectory* reference = nullptr;         ///< required, world frame
  Eigen::Vector2d goal{0.0, 0.0};                            ///< the last waypoint, world
  geometry::Pose2 initial_pose;                              ///< world pose of the odometry origin
  localization::LocalizationRunner* localization = nullptr;  ///< null: odometry only
  telemetry::TelemetryWorker* telemetry = nullptr;           ///< null: no telemetry
  const GroundTruth* truth = nullptr;                        ///< null: not simulated
  /// The stop zone, the local layer, waiting and bumps after the tracker; null: the sonar
  /// reactions of table 1 alone (and a bump ends the run).
  AvoidanceStep* avoidance = nullptr;
  const std::atomic<bool>* stop = nullptr;  ///< set by the signal thread
  /// Set by the command listener (CMD_STOP): the same safe stop, fault "stop requested by
  /// command". Null: no command listener.
  const std::atomic<bool>* command_stop = nullptr;
  /// Pause, cancel and set_pose (the service); null: none.
  LoopRequests* requests = nullptr;
  /// Adds counters kept outside the loop (the robot link's, the command listener's) to each
  /// status about to be offered. Loop thread; must not block. Empty: none.
  std::function<void(p3dx::status_t&)> annotate_status;
};

/// The loop's own parameters (the daemon fills them from the `control` section).
struct LoopOptions {
  double rate_hz = 10.0;                ///< loop rate, Hz (> 0)
  double no_progress_timeout_s = 30.0;  ///< no progress for this long ends the run
  double link_timeout_s = 5.0;          ///< a lost link for this long ends the run (fault: link)
  double status_period_s = 1.0;         ///< P3DX_STATUS period (and on every mode change)
  /// P3DX_AVOIDANCE period (and when the avoidance step's mode or detour changes)
  double avoidance_period_s = 0.5;
  /// P3DX_SIM_TRUTH period, with a GroundTruth (the simulator's people and obstacles)
  double sim_truth_period_s = 0.2;
  double convergence_e_y = 0.05;   ///< m: cross-track figures count after |e_y| first drops below
  double max_duration_s = 3600.0;  ///< hard cap on a run (loop clock)
  /// Factors on the command while the localization is uncertain or lost (it slows down rather
  /// than drive on a belief it cannot trust).
  localization::SpeedScales speed_scales;
  double speed_scale_rate = 1.0;  ///< 1/s: the fastest change of that factor
  /// Lost: stop, turn on the spot while the filter sweeps, go on from its answer (MCL only).
  RelocalizeOptions relocalize;
};

/// Runs the loop until the goal, a failure, or a stop request. Not copyable.
class ControlLoop {
 public:
  /// @throws std::invalid_argument when a required part is missing or the reference is short.
  ControlLoop(const LoopWiring& wiring, const control::TrackerParams& tracker,
              const control::SonarReactionParams& sonar, const LoopOptions& options = {});

  /// Runs on the calling thread until the run ends; the robot is commanded to stop (zero) at
  /// the end. Never throws. The summary's truth figures are filled when a GroundTruth is wired.
  RunSummary run();

 private:
  LoopWiring w_;
  LoopOptions options_;
  control::Tracker tracker_;
};

}  // namespace p3dx::daemon
