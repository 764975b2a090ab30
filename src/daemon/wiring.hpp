#pragma once
/// @file
/// Private to the daemon: the factories runDaemon wires a run from, one part each (the clock,
/// the robot, the localization, the telemetry, the command channel, the control thread).
/// Each names the part in its DaemonError.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "p3dx/arcos/arcos_robot.hpp"
#include "p3dx/daemon/avoidance_step.hpp"
#include "p3dx/daemon/command_listener.hpp"
#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/control_loop.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/localization/localization_runner.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/telemetry/fanout_publisher.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace lcm {
class LCM;
}

namespace p3dx::daemon::wiring {

/// The map of the configuration. @throws DaemonError "map: ...".
map::OccupancyGrid loadMap(const DaemonConfig& config);

/// Simulated time (robot::ManualClock) or CLOCK_MONOTONIC (robot::SteadyClock, spinning the
/// last @p wake_spin_s before each deadline).
std::unique_ptr<robot::Clock> makeClock(bool simulated_time, double wake_spin_s);

/// The ARCOS driver's parameters of the configuration (link, port, host, speed limits, the
/// loop's heartbeat) and the stop flag that ends a handshake at once (may be null).
arcos::DriverParams driverParams(const DaemonConfig& config, const std::atomic<bool>* stop_request);

/// A robot configured and activated, and what only a simulator knows (null for a real robot).
struct RobotParts {
  std::unique_ptr<robot::RobotInterface> robot;
  std::unique_ptr<GroundTruth> truth;
  arcos::ArcosRobot* arcos = nullptr;  ///< `robot` when it is the ARCOS driver (its counters)
};

/// The simulator on `grid` (its true start: `initial_pose` + sim.initial_pose_offset) or the
/// ARCOS driver. @throws DaemonError naming the robot and its lastError().
RobotParts makeRobot(const DaemonConfig& config, const map::OccupancyGrid& grid,
                     const geometry::Pose2& initial_pose, robot::Clock& clock,
                     const std::atomic<bool>* stop_request);

/// MCL against the map, started (inline when `synchronous`, else on its own thread unless
/// localization.threaded is false); null for localization.mode odometry.
std::unique_ptr<localization::LocalizationRunner> makeLocalization(
    const DaemonConfig& config, const map::OccupancyGrid& grid, const geometry::Pose2& initial_pose,
    bool synchronous);

/// The avoidance step over the map (its distance field built here) for the mission; it plans
/// on a worker thread unless `simulated_time`. Null when avoidance.enabled is false.
std::unique_ptr<AvoidanceStep> makeAvoidance(const DaemonConfig& config,
                                             const map::OccupancyGrid& grid, const Mission& mission,
                                             bool simulated_time);

/// LCM (or the caller's publisher) and the --record log behind one worker thread; no worker
/// when there is nowhere to publish. @throws DaemonError "telemetry: ...".
struct Telemetry {
  std::unique_ptr<telemetry::FanoutPublisher> fanout;
  std::unique_ptr<telemetry::TelemetryWorker> worker;  ///< null: no telemetry
  telemetry::LogPublisher* record = nullptr;           ///< the --record log, owned by fanout
};
/// @p extra (may be null) is fed every message too (ProgressLines). @p utime_offset_us moves
/// the loop's clock to the Unix epoch in what is published (TelemetryWorkerOptions).
Telemetry makeTelemetry(const DaemonConfig& config, const RunOptions& options,
                        std::int64_t utime_offset_us,
                        std::unique_ptr<telemetry::Publisher> extra = nullptr);

/// While it lives, the filter's thinned belief goes to @p worker (P3DX_PARTICLES) every
/// @p period_s, built and offered on the filter's own thread; it stops that before it goes, so
/// declare it after the worker and the runner it joins (either may be null: nothing then).
class ParticleFeed {
 public:
  ParticleFeed(localization::LocalizationRunner* runner, telemetry::TelemetryWorker* worker,
               double period_s);
  ~ParticleFeed();
  ParticleFeed(const ParticleFeed&) = delete;
  ParticleFeed& operator=(const ParticleFeed&) = delete;

 private:
  localization::LocalizationRunner* runner_ = nullptr;
};

/// Where P3DX_COMMAND is listened for: the caller's LCM instance, or one of our own on the
/// telemetry URL; none when telemetry is disabled or a caller's publisher replaces LCM.
struct CommandChannel {
  std::unique_ptr<lcm::LCM> own;
  lcm::LCM* lcm = nullptr;  ///< null: no command listener
  /// Our own instance's URL (its udpm socket gets the group filter); empty for the caller's.
  std::string own_url;
};
CommandChannel openCommandChannel(const DaemonConfig& config, const RunOptions& options);

/// A started listener on the channel (commands already waiting are handled before it
/// returns). @throws DaemonError "telemetry: ...".
std::unique_ptr<CommandListener> startCommandListener(const DaemonConfig& config,
                                                      const CommandChannel& channel,
                                                      CommandHandlers handlers);

/// The loop's parameters of the `control` section, and the speed scales of `localization`.
LoopOptions loopOptions(const ControlConfig& control, const LocalizationConfig& localization);

/// How the control thread is set up (real time; all best effort).
struct ControlThreadSetup {
  int priority = 0;          ///< SCHED_FIFO priority; 0: the normal scheduler
  int timer_slack_ns = 0;    ///< PR_SET_TIMERSLACK; 0: left as it is
  bool lock_memory = false;  ///< mlockall(MCL_CURRENT) and a pre-faulted stack
  int cpu = -1;              ///< pin to this CPU; -1: not pinned
};

/// What the control thread was granted (RunSummary::realtime_scheduling, timer_slack_ns,
/// memory_locked, cpu).
struct ControlThreadFigures {
  bool fifo = false;
  long timer_slack_ns = -1;  ///< read back (PR_GET_TIMERSLACK)
  bool memory_locked = false;
  int cpu = -1;
};

/// Runs @p body on its own thread set up as @p setup says and waits.
ControlThreadFigures runOnControlThread(const std::function<void()>& body,
                                        const ControlThreadSetup& setup);

}  // namespace p3dx::daemon::wiring
