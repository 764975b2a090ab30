#pragma once
/// @file
/// The loop's progress watchdog: a run that has not moved on along its reference for a while is
/// stuck (an obstacle it cannot pass, a robot that ignores its commands) and fails. Real-time
/// safe.

namespace p3dx::control {
struct TrackOutput;
}

namespace p3dx::daemon {

/// How far the run is, m: the arc length of the nearest reference sample while tracking; past
/// the last sample (regulating into the goal), beyond the reference's length as the distance to
/// the goal shrinks. A turn on the spot changes neither: it is short, neither progress nor a
/// failure. `total_length` is the reference's arc length, m.
double progressMetric(const control::TrackOutput& out, double total_length);

/// Fails a run whose progress metric has not grown by `min_step` (m) for longer than `timeout`.
class ProgressWatchdog {
 public:
  /// @param start_s the loop clock at the start of the run (s).
  ProgressWatchdog(double timeout_s, double start_s, double min_step = 0.05)
      : timeout_s_(timeout_s), min_step_(min_step), since_s_(start_s) {}

  /// Restarts the timeout (the link came back after a fault), keeping the best progress.
  void rearm(double now_s) { since_s_ = now_s; }

  /// One cycle's progress metric; true when the run has made no progress for too long.
  bool stalled(double metric, double now_s);

 private:
  double timeout_s_;
  double min_step_;
  double best_ = -1e300;
  double since_s_;
};

}  // namespace p3dx::daemon
