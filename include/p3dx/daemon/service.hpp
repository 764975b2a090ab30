#pragma once
/// @file
/// The daemon as a service (docs/service.md): between missions it holds the robot still,
/// keeps localizing and publishing, and waits for goals. A goal or a mission (a command) is
/// planned off the loop thread from where the robot is, answered (accepted, or rejected with the
/// planner's reason), tracked by a ControlLoop, and answered again when it ends (done, or failed
/// with the outcome). Pause, resume, cancel and set_pose act on the running mission through
/// LoopRequests; stop ends the mission (the service goes on); SIGTERM ends the service.
///
/// Threads: the command listener calls the on*() methods (they only set atomics and fill
/// mailboxes); run() is the control thread and owns the robot; planning runs on a thread of
/// its own per request; replies go out through the telemetry worker, lines through a LineSink.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "p3dx/daemon/avoidance_step.hpp"
#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/control_loop.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace p3dx::daemon {

/// Lines for a person (stdout) and the summary log, written by a thread of their own so that
/// whoever hands them over never waits for a terminal, a pipe or a disk. Bounded: when the
/// writer falls behind by `capacity` lines, new lines are dropped and counted.
class LineSink {
 public:
  /// @p out receives each line (with its newline); it runs on the sink's thread.
  explicit LineSink(std::function<void(const std::string&)> out, std::size_t capacity = 256);
  ~LineSink();
  LineSink(const LineSink&) = delete;
  LineSink& operator=(const LineSink&) = delete;
  /// Queues a line (a newline is added); never blocks on the output.
  void push(std::string line);
  /// Writes what is queued and ends the thread. Idempotent.
  void close();
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  void run();
  std::function<void(const std::string&)> out_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::string> queue_;
  bool closing_ = false;
  std::atomic<std::uint64_t> dropped_{0};
  std::thread thread_;
};

/// What a service is wired to (built by runDaemon). Pointers must outlive run().
struct ServiceWiring {
  robot::RobotInterface* robot = nullptr;                    ///< required; activated
  robot::Clock* clock = nullptr;                             ///< required
  localization::LocalizationRunner* localization = nullptr;  ///< null: odometry only
  telemetry::TelemetryWorker* telemetry = nullptr;           ///< null: no telemetry or replies
  const GroundTruth* truth = nullptr;                        ///< null: not simulated
  const std::atomic<bool>* stop = nullptr;                   ///< SIGTERM: the service ends
  const map::ConfigSpace* cspace = nullptr;                  ///< required: goals are planned here
  /// The avoidance of one mission (null: the sonar table alone); empty: none.
  std::function<std::unique_ptr<AvoidanceStep>(const Mission&)> make_avoidance;
  geometry::Pose2 odom_origin;  ///< world pose of the odometry frame (the start pose)
  LineSink* lines = nullptr;    ///< progress and summary lines; null: none
  /// Called with each finished mission's summary (the summary log); may be empty.
  std::function<void(const RunSummary&)> on_summary;
  /// Adds counters kept outside the loop (the robot link's, the command listener's) to each
  /// status about to be offered. Loop thread; must not block. Empty: none.
  std::function<void(p3dx::status_t&)> annotate_status;
};

/// Figures of a whole service session.
struct ServiceResult {
  std::uint64_t missions = 0;   ///< missions started
  std::uint64_t succeeded = 0;  ///< of which reached their goal
  RunSummary last;              ///< the last mission's summary (outcome kStopped: none)
  bool realtime_scheduling = false;
};

class Service : public LoopRequests {
 public:
  /// @throws std::invalid_argument when a required part is missing.
  Service(const DaemonConfig& config, const ServiceWiring& wiring, const LoopOptions& loop);
  ~Service() override;
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  /// Listener thread: a goto, mission, cancel, pause, resume or set_pose that passed the
  /// listener's checks. Never blocks; the answer goes out on the reply channel.
  void onCommand(const p3dx::command_t& cmd);
  /// Listener thread: stop. The running mission ends (stopped); the service stays.
  void onStop(const std::string& reason);
  /// Listener thread: the listener's own answer to @p cmd (a failed check when @p why is not
  /// empty, else a stop or plan request done), replied and counted with the service's own.
  void onAnswered(const p3dx::command_t& cmd, const std::string& why);
  /// Commands accepted and rejected so far (any thread).
  std::uint64_t accepted() const { return accepted_.load(); }
  std::uint64_t rejected() const { return rejected_.load(); }

  /// The control thread: runs @p first (the configured mission) if given, then serves until
  /// the stop flag is set. The robot is commanded to zero whenever no mission runs.
  ServiceResult run(const Mission* first);

  // LoopRequests, for the running mission's loop (loop thread).
  bool paused() const override;
  const char* cancelled() const override;
  std::optional<PoseReset> takePoseReset() override;
  void originMoved(const geometry::Pose2& odom_origin) override;
  void annotate(p3dx::status_t& status) const override;

 private:
  struct Request {  // a goal or mission waiting to be planned
    p3dx::command_t cmd;
  };
  struct Planned {
    bool ok = false;
    std::string error;
    Mission mission;
  };

  void reply(const p3dx::command_t& cmd, std::int8_t result, const std::string& reason);
  Planned plan(const p3dx::command_t& cmd, const geometry::Pose2& from) const;
  RunSummary runMission(const Mission& mission, const p3dx::command_t* cmd);
  void line(const std::string& text);

  const DaemonConfig& config_;
  ServiceWiring w_;
  LoopOptions loop_options_;

  // Listener -> loop thread.
  std::atomic<bool> paused_{false};
  std::atomic<int> cancel_{0};  // 0 none, 1 cancel, 2 stop, 3 replaced by a newer goal
  mutable std::mutex mailbox_mutex_;
  std::optional<Request> request_;           // guarded
  std::optional<PoseReset> pose_;            // guarded
  std::optional<p3dx::command_t> pose_cmd_;  // guarded: the set_pose to answer
  std::atomic<bool> mission_running_{false};
  std::atomic<std::int64_t> mission_id_{0};
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::string last_rejection_;  // guarded by mailbox_mutex_
};

}  // namespace p3dx::daemon
