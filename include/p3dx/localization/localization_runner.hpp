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

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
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

/// A thinned copy of the belief (Localizer::sampleParticles), for viewers.
struct ParticleCloud {
  static constexpr std::size_t kCapacity = 400;  ///< hypotheses at most
  std::array<ParticleSample, kCapacity> samples{};
  std::size_t count = 0;  ///< valid samples
  int total = 0;          ///< hypotheses in the belief
  double stamp_s = -1.0;  ///< stamp of the input of the update the belief is from
};

/// Receives a ParticleCloud (LocalizationRunner::setCloudSink).
using CloudSink = std::function<void(const ParticleCloud&)>;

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

  /// From now on, after an update whose input is at least @p period_s (input stamps) after the
  /// last cloud's, calls @p sink with a thinned copy of the belief, on the thread that updates
  /// the localizer (threaded: the worker; synchronous: push()'s caller), so that the control
  /// loop never builds it. An empty sink or a period <= 0 stops it. Once this returns, a sink
  /// it replaced is not called again (the caller may destroy what the sink refers to). The sink
  /// must not block. No cloud from a localizer without particles.
  void setCloudSink(CloudSink sink, double period_s);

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
  // Hands a cloud to the sink when one is due (on the thread that updates the localizer).
  void offerCloud(double stamp_s);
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

  // Held while a cloud is sampled and handed over, so that setCloudSink() waits for a call of
  // the sink it replaces to end.
  std::mutex cloud_mutex_;
  CloudSink cloud_sink_;            // guarded by cloud_mutex_
  double cloud_period_s_ = 0.0;     // guarded by cloud_mutex_
  double last_cloud_stamp_s_ = -1;  // guarded by cloud_mutex_
  ParticleCloud cloud_;             // guarded by cloud_mutex_; reused

  std::thread worker_;
};

}  // namespace p3dx::localization
