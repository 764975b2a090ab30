#pragma once
/// @file
/// Timing figures of the control loop: period, wake-up lateness against the absolute
/// deadline, compute time, overruns. Fixed-size histograms: recording never allocates.

#include <array>
#include <cstdint>

namespace p3dx::daemon {

/// A histogram of durations (s) with 1 us bins up to 20 ms and 1 ms bins up to 2 s (beyond:
/// clamped into the last bin); the maximum is kept exactly. Real-time safe.
class DurationHistogram {
 public:
  /// Records one duration, s (negative values count as 0).
  void add(double seconds);
  /// The q-quantile (0..1) at bin resolution, s; 0 when empty.
  double quantile(double q) const;
  double max() const { return max_; }
  std::uint64_t count() const { return count_; }

 private:
  static constexpr int kFineBins = 20000;   // 1 us each
  static constexpr int kCoarseBins = 1980;  // 1 ms each, from 20 ms to 2 s
  std::array<std::uint32_t, kFineBins + kCoarseBins> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

/// What the loop reports about its own timing (the `loop` object of the run summary).
struct LoopFigures {
  double period_s = 0.0;       ///< configured period
  double period_mean_s = 0.0;  ///< measured mean period between cycle starts
  double lateness_p50_s = 0.0;
  double lateness_p99_s = 0.0;
  double lateness_max_s = 0.0;
  double compute_p50_s = 0.0;
  double compute_p99_s = 0.0;
  double compute_max_s = 0.0;
  std::uint64_t overruns = 0;  ///< cycles whose work passed the next deadline
  std::uint64_t cycles = 0;
};

/// Accumulates the loop's timing. Owned by the loop thread; copy figures() out.
class LoopStats {
 public:
  explicit LoopStats(double period_s) : period_s_(period_s) {}
  /// One cycle: its wake-up time and deadline (loop clock, s) and its compute time (s).
  void record(double wake_s, double deadline_s, double compute_s);
  /// Counts an overrun (the cycle ended after the next deadline).
  void addOverrun() { ++overruns_; }
  /// The absolute deadline after `deadline_s` (one period later); when `now_s` is already past
  /// it, an overrun is counted and the missed slots are skipped (re-based, never accumulated).
  double nextDeadline(double deadline_s, double now_s);
  LoopFigures figures() const;

 private:
  double period_s_;
  DurationHistogram lateness_;
  DurationHistogram compute_;
  double first_wake_s_ = 0.0;
  double last_wake_s_ = 0.0;
  std::uint64_t cycles_ = 0;
  std::uint64_t overruns_ = 0;
};

}  // namespace p3dx::daemon
