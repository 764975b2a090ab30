#pragma once
/// @file
/// One job at a time on a thread of its own: an owner hands work off at one point of its
/// sequence and collects it at a later, fixed point (wait()), so that what the work decides does
/// not depend on when the thread ran it (ParticleFilter's path check, docs/localization.md,
/// "Path check"). The thread starts with the first job and is joined in the destructor.
///
/// Thread safety: start(), wait() and busy() are for the owner's thread; the job runs on the
/// job's thread and must touch only what the owner leaves alone until wait() returns.

#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

namespace p3dx::localization {

/// A thread that runs one job at a time, handed over by start() and collected by wait().
class BackgroundJob {
 public:
  BackgroundJob() = default;
  /// Waits for the job (its result is dropped) and joins the thread.
  ~BackgroundJob();
  /// Copying and moving wait for the source's job first (a job may refer to its owner's
  /// members, which the owner's copy or move reads next); the copy has no thread of its own
  /// until its first job, the move takes the source's.
  BackgroundJob(const BackgroundJob& other);
  BackgroundJob& operator=(const BackgroundJob& other);
  BackgroundJob(BackgroundJob&& other) noexcept;
  BackgroundJob& operator=(BackgroundJob&& other) noexcept;

  /// Runs `job` on the thread (started here the first time). A job still running is waited for
  /// first. Allocates only the first time (the thread) and when `job` does not fit
  /// std::function's small buffer.
  void start(std::function<void()> job);
  /// Waits for the job started last to end; returns the seconds it waited (0 when the job had
  /// ended, or there was none). Rethrows what the job threw.
  double wait();
  /// A job was started and not waited for.
  bool busy() const { return pending_; }

 private:
  struct State {
    std::mutex mutex;
    std::condition_variable cv;
    std::function<void()> job;  // guarded by mutex
    bool has_job = false;       // guarded by mutex: job not yet taken
    bool running = false;       // guarded by mutex: taken and not ended
    bool stop = false;          // guarded by mutex
    std::exception_ptr error;   // guarded by mutex: what the last job threw
    std::thread thread;
  };
  static void run(State& state);
  // Waits for the job without a result (copies, moves, the destructor).
  void settle() const;
  void shutDown();

  std::unique_ptr<State> state_;
  bool pending_ = false;
};

}  // namespace p3dx::localization
