#include "p3dx/daemon/progress_watchdog.hpp"

#include "p3dx/control/tracker.hpp"

namespace p3dx::daemon {

namespace {
// While regulating, the goal distance counts on top of the reference's length (plus a margin
// larger than any goal distance the regulator starts from), so it always exceeds tracking.
constexpr double kRegulatingOffset = 10.0;  // m
}  // namespace

double progressMetric(const control::TrackOutput& out, double total_length) {
  return out.phase == control::TrackPhase::kRegulating
             ? total_length + kRegulatingOffset - out.goal_distance
             : out.progress * total_length;
}

bool ProgressWatchdog::stalled(double metric, double now_s) {
  if (metric > best_ + min_step_) {
    best_ = metric;
    since_s_ = now_s;
    return false;
  }
  return now_s - since_s_ > timeout_s_;
}

}  // namespace p3dx::daemon
