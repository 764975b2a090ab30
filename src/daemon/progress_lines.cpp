#include "p3dx/daemon/progress_lines.hpp"

#include <cmath>
#include <cstdio>

#include "p3dx/daemon/service.hpp"

namespace p3dx::daemon {

ProgressLines::ProgressLines(const telemetry::Channels& channels, double period_s, LineSink& lines)
    : channels_(channels), period_s_(period_s), lines_(lines) {}

bool ProgressLines::publish(const std::string& channel, const void* data, std::size_t size) {
  if (channel == channels_.status) {
    p3dx::status_t s{};
    if (telemetry::decode(data, size, s)) {
      // A new mission starts its lines afresh.
      if (s.mode != status_.mode && s.mode == p3dx::status_t::MODE_TRACKING) next_s_ = -1.0;
      status_ = std::move(s);
    }
  } else if (channel == channels_.sonar) {
    p3dx::sonar_t s{};
    if (telemetry::decode(data, size, s)) {
      nearest_m_ = -1.0;
      for (const double r : s.range) {
        if (std::isfinite(r) && r > 0.0 && (nearest_m_ < 0.0 || r < nearest_m_)) nearest_m_ = r;
      }
    }
  } else if (channel == channels_.state) {
    if (!telemetry::decode(data, size, state_)) return true;
    have_state_ = true;
    const bool moving = status_.mode == p3dx::status_t::MODE_TRACKING ||
                        status_.mode == p3dx::status_t::MODE_PAUSED ||
                        status_.mode == p3dx::status_t::MODE_WAITING;
    const double t = static_cast<double>(state_.utime) * 1e-6;
    if (!moving || period_s_ <= 0.0) return true;
    if (next_s_ < 0.0) next_s_ = t + period_s_;
    if (t >= next_s_) {
      lines_.push(line());
      next_s_ += period_s_;
      if (next_s_ <= t) next_s_ = t + period_s_;
    }
  }
  return true;  // a person's lines never count as a telemetry failure
}

std::string ProgressLines::line() const {
  char buf[256];
  const double spread = std::hypot(state_.est_std_x, state_.est_std_y);
  std::snprintf(buf, sizeof buf,
                "progress %3.0f%% at (%.2f, %.2f, %+.2f rad), %.2f m/s, nearest sonar %s, "
                "spread %s, %s",
                status_.progress * 100.0, state_.pose_x, state_.pose_y, state_.pose_theta,
                state_.v_meas,
                nearest_m_ < 0.0 ? "-" : (std::to_string(nearest_m_).substr(0, 4) + " m").c_str(),
                state_.has_estimate ? (std::to_string(spread).substr(0, 4) + " m").c_str() : "-",
                telemetry::modeName(status_.mode));
  return buf;
}

}  // namespace p3dx::daemon
