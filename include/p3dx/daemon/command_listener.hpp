#pragma once
/// @file
/// The daemon's command listener: a thread subscribed to NAME_COMMAND (p3dx::command_t) on an
/// lcm::LCM instance. It decodes each command, drops those addressed to another robot, checks
/// the rest (docs/service.md): a signature by a listed key, a fresh sequence number and time,
/// well-formed points. Then it calls the matching handler, or `rejected` with the reason. The
/// handlers the daemon installs only set atomic flags, fill a mailbox or offer a message to the
/// telemetry worker, so the listener never touches the control loop's state.
///
/// It handles LCM with a short timeout, so stop() joins it promptly. Subscribes through
/// telemetry::LcmSubscription (LCM 1.3.1's C++ subscribe() trips UBSan).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "p3dx/auth/command_auth.hpp"
#include "p3dx/telemetry/lcm_subscriber.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace p3dx::daemon {

/// What to do on each command. Called on the listener's thread; an empty function ignores it.
/// Handlers must not block for long and must not throw.
struct CommandHandlers {
  std::function<void()> publish_plan;                   ///< CMD_PUBLISH_PLAN
  std::function<void(const std::string& reason)> stop;  ///< CMD_STOP, with its reason
  /// Every other command that passed the checks (goto, mission, cancel, pause, resume,
  /// set_pose); it answers the command itself (the reply names the command's key and seq).
  std::function<void(const p3dx::command_t&)> command;
  /// A command addressed to this robot that failed a check, and why; also for a stop and a
  /// plan request, after their handler ran, with an empty reason: "accepted".
  std::function<void(const p3dx::command_t&, const std::string& why)> answered;
};

/// Counters of a CommandListener (monotonic; read at any time from any thread).
struct CommandStats {
  std::uint64_t received = 0;       ///< messages on the channel
  std::uint64_t plan_requests = 0;  ///< CMD_PUBLISH_PLAN handled
  std::uint64_t stop_requests = 0;  ///< CMD_STOP handled
  std::uint64_t unknown = 0;        ///< decoded, but an unknown command code
  std::uint64_t malformed = 0;      ///< not a complete p3dx::command_t
  std::uint64_t rate_limited = 0;   ///< CMD_PUBLISH_PLAN dropped: sooner than plan_min_interval
  std::uint64_t other_robot = 0;    ///< addressed to another robot's name: ignored
  std::uint64_t accepted = 0;       ///< passed every check and handed to a handler
  std::uint64_t rejected = 0;       ///< failed a check (signature, key, replay, time, points)
};

/// Options of a CommandListener.
struct CommandListenerOptions {
  std::string channel = telemetry::kCommandChannel;  ///< the channel (an exact name)
  int poll_timeout_ms = 50;                          ///< lcm_handle_timeout period (>= 1)
  /// CMD_PUBLISH_PLAN is a 30-byte request that puts a plan of up to hundreds of KB on the
  /// network: at most one per this interval is honoured, the others are counted and dropped.
  double plan_min_interval_s = 1.0;
  /// The URL the LCM instance was opened with. A udpm:// URL gets a socket filter that
  /// drops every datagram not addressed to its group (telemetry/udpm_filter.hpp): a unicast
  /// to the port is not a way in. Empty or another provider: no filter.
  std::string lcm_url;
  /// This daemon's robot.name: commands for any other name are ignored (counted).
  std::string robot = "p3dx";
  /// The public keys whose signed commands are accepted. Empty: every motion or pose command
  /// is refused (closed by default).
  std::vector<auth::PublicKey> keys;
  /// CMD_STOP and CMD_PUBLISH_PLAN unsigned (they cannot move the robot). A signed one is
  /// checked like any other command.
  bool unsigned_stop = true;
  auth::VerifierOptions verifier;
  /// The wall clock a command's time is checked against, us since the Unix epoch (tests
  /// replace it); empty: the system's.
  std::function<std::int64_t()> wall_clock_us;
};

/// Subscribes at construction; start() runs the thread; stop() (or the destructor) joins it.
class CommandListener {
 public:
  /// Subscribes on @p lcm (which must outlive this object; only this listener may call its
  /// handle functions). @throws std::runtime_error when the LCM instance is not good or the
  /// subscription or the udpm filter fails; std::invalid_argument for a poll timeout < 1 ms.
  CommandListener(lcm::LCM& lcm, CommandHandlers handlers, CommandListenerOptions options = {});

  /// stop().
  ~CommandListener();

  CommandListener(const CommandListener&) = delete;
  CommandListener& operator=(const CommandListener&) = delete;

  /// Starts the thread (once; later calls do nothing).
  void start();

  /// Ends the thread and joins it (within about one poll timeout), then handles, on the calling
  /// thread, the commands already received by LCM but not yet handled, so a command sent before
  /// stop() is never lost. Idempotent; after it nothing is handled any more.
  void stop();

  /// Handles every command already waiting, on the calling thread, without blocking. Only when
  /// the thread is not running (before start() or after stop()); returns the number handled.
  int handlePending();

  /// The counters so far.
  CommandStats stats() const noexcept;

  /// The reason of the last CMD_STOP handled (empty when none).
  std::string lastStopReason() const;

  /// Why the last command was rejected, "" when none was.
  std::string lastRejection() const;

 private:
  void run();
  void onMessage(const void* data, std::size_t size);
  // Empty when @p cmd may be acted on; else why not.
  std::string check(const p3dx::command_t& cmd);
  void reject(const p3dx::command_t& cmd, const std::string& why);

  lcm::LCM& lcm_;
  CommandHandlers handlers_;
  CommandListenerOptions options_;

  std::atomic<bool> stopping_{false};
  bool started_ = false;
  bool stopped_ = false;

  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> plan_requests_{0};
  std::atomic<std::uint64_t> stop_requests_{0};
  std::atomic<std::uint64_t> unknown_{0};
  std::atomic<std::uint64_t> malformed_{0};
  std::atomic<std::uint64_t> rate_limited_{0};
  std::atomic<std::uint64_t> other_robot_{0};
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
  auth::CommandVerifier verifier_;                        // listener thread only
  bool plan_published_ = false;                           // listener thread only
  std::chrono::steady_clock::time_point last_plan_time_;  // listener thread only

  mutable std::mutex reason_mutex_;
  std::string last_stop_reason_;
  std::string last_rejection_;

  std::unique_ptr<telemetry::LcmSubscription> subscription_;
  std::thread thread_;
};

}  // namespace p3dx::daemon
