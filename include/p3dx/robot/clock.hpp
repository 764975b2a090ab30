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
class SteadyClock final : public Clock {
 public:
  double now() const override;
  void sleepUntil(double t) override;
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
