#pragma once
/// @file
/// Time sources for the loop. The daemon runs on a SteadyClock in real time and on a
/// ManualClock for fast, deterministic simulation (sleepUntil jumps instead of waiting).

namespace p3dx::robot {

/// A monotonic time source, seconds.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const = 0;
  /// Blocks until now() >= t (absolute deadline). Returns immediately when t is past.
  virtual void sleepUntil(double t) = 0;
};

/// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME): deadlines do not drift.
///
/// With a spin of s > 0 it sleeps until s before the deadline and then reads the clock until the
/// deadline: a virtual machine's (or a busy kernel's) timer wake-up can be 100-200 us late even
/// under SCHED_FIFO (docs/daemon.md, "Loop timing"), the spin is not, at the cost of s of CPU
/// each cycle.
class SteadyClock final : public Clock {
 public:
  explicit SteadyClock(double spin_s = 0.0) : spin_s_(spin_s > 0.0 ? spin_s : 0.0) {}
  double now() const override;
  void sleepUntil(double t) override;

 private:
  double spin_s_;
};

/// Simulated time: starts at 0 and advances only through sleepUntil / advance.
class ManualClock final : public Clock {
 public:
  double now() const override { return now_; }
  void sleepUntil(double t) override {
    if (t > now_) now_ = t;
  }

 private:
  double now_ = 0.0;
};

}  // namespace p3dx::robot
