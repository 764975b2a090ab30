#pragma once
/// @file
/// Runs a Localizer so that the control loop never waits for it: inline (synchronous; for
/// fast, deterministic simulation) or on its own thread fed through a single-slot mailbox
/// (threaded; for real time).
///
/// Thread safety: push() and latest() may be called from one control thread while the worker
/// thread updates the localizer; they only copy a fixed-size snapshot under a mutex that no one
/// holds for longer than that copy (never during a filter update), allocate nothing and never
/// wait for the filter. start()/stop() and the destructor are for the owning (main) thread.

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include "p3dx/localization/localizer.hpp"

namespace p3dx::localization {

/// How the runner executes the localizer.
enum class RunMode {
  kSynchronous,  ///< push() updates the localizer inline (bounded by the particle count)
  kThreaded,     ///< a worker thread updates it with the latest pushed input
};

/// One input: what the robot reported.
struct LocalizationInput {
  geometry::Pose2 odom;  ///< odometry pose at stamp_s
  SonarArray sonar{};
  double stamp_s = 0.0;  ///< s, the clock of the sonar stamps
};

/// The latest output of the localizer.
struct LocalizationSnapshot {
  geometry::Pose2 correction;  ///< world <- odom
  geometry::Pose2 estimate;    ///< world pose at stamp_s
  Spread spread;
  Health health;
  double stamp_s = -1.0;     ///< stamp of the input it was computed from; < 0: none yet
  std::uint64_t inputs = 0;  ///< inputs processed
  std::uint64_t filter_updates = 0;
  std::uint64_t dropped = 0;  ///< inputs overwritten in the mailbox before the worker took them
};

/// Owns a localizer and runs it.
class LocalizationRunner {
 public:
  /// @throws std::invalid_argument for a null localizer.
  LocalizationRunner(std::unique_ptr<Localizer> localizer, RunMode mode);
  /// Stops the worker (joins it).
  ~LocalizationRunner();
  LocalizationRunner(const LocalizationRunner&) = delete;
  LocalizationRunner& operator=(const LocalizationRunner&) = delete;

  /// Starts the worker thread (threaded mode; no-op in synchronous mode or when running).
  void start();
  /// Stops and joins the worker; pending input is dropped. Idempotent.
  void stop();

  /// Hands the latest robot input over. Synchronous: updates the localizer now. Threaded:
  /// overwrites the mailbox and wakes the worker; never blocks on the filter.
  void push(const LocalizationInput& input);
  /// Asks for Localizer::resetTo(robot_world, std) (`set_pose` with a pose). Thread-safe: the
  /// reset is applied on the localizer's thread before its next update (synchronous mode: at
  /// the next push()), so it never races an update; a later request replaces one not yet
  /// applied. Returns false (and asks nothing) for an invalid pose or std (validReset()).
  bool requestResetTo(const geometry::Pose2& robot_world, double std_x, double std_y,
                      double std_theta);
  /// Asks for Localizer::resetGlobal() (`set_pose` without a pose: global localization), as
  /// requestResetTo(). Whether the localizer could is seen in latest().health.resets.
  void requestResetGlobal();
  /// Asks for Localizer::startSweep() (the loop is about to turn the robot on the spot), applied
  /// as requestResetTo(); whether it started is seen in latest().health.sweeping.
  void requestSweep();
  /// The latest snapshot (copy); never blocks on the filter.
  LocalizationSnapshot latest() const;
  /// compose(latest().correction, odom): the world pose for a newer odometry pose.
  geometry::Pose2 worldPose(const geometry::Pose2& odom) const;

  RunMode mode() const { return mode_; }
  /// The localizer. Only safe to touch when no worker runs (synchronous mode, or stopped).
  const Localizer& localizer() const { return *localizer_; }

 private:
  // A reset asked for and not yet applied.
  struct ResetRequest {
    enum class Kind { kNone, kPose, kGlobal } kind = Kind::kNone;
    geometry::Pose2 pose;
    double std_x = 0.0, std_y = 0.0, std_theta = 0.0;
  };
  void run();
  void publish(const LocalizationInput& input, std::uint64_t dropped);
  // Applies a pending reset (on the thread that updates the localizer).
  void applyReset();

  std::unique_ptr<Localizer> localizer_;
  RunMode mode_;

  mutable std::mutex snapshot_mutex_;
  LocalizationSnapshot snapshot_;

  std::mutex mailbox_mutex_;
  std::condition_variable mailbox_cv_;
  LocalizationInput mailbox_;
  bool mailbox_full_ = false;
  bool stop_requested_ = false;
  ResetRequest reset_;            // guarded by mailbox_mutex_
  bool sweep_requested_ = false;  // guarded by mailbox_mutex_
  std::uint64_t dropped_ = 0;

  std::thread worker_;
};

}  // namespace p3dx::localization
