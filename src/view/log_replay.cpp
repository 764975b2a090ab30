#include "p3dx/view/log_replay.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <regex>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace p3dx::view {

LogReplay::LogReplay(const std::string& path, ViewFleet& model) : model_(model) {
  telemetry::LogReader reader(path);
  const std::regex channels(model.channelRegex());
  const std::regex clocked(".*_(STATE|SONAR)");
  telemetry::LogEvent e;
  telemetry::LogStatus status;
  constexpr std::int64_t kUnset = std::numeric_limits<std::int64_t>::min();
  std::optional<std::int64_t> loop_us;  // the loop's clock, from the last state or sonar
  while ((status = reader.next(e)) == telemetry::LogStatus::kOk) {
    if (!std::regex_match(e.channel, channels)) continue;
    // The timeline is the control loop's own clock (state_t / sonar_t utime): simulated time
    // for a fast run, whatever stamps the recorder put on the events (lcm-logger: the receive
    // time; p3dxd --record: its LogStamp). Other messages take the time of the state before
    // them (replies carry the wall clock, not the loop's).
    if (std::regex_match(e.channel, clocked)) {
      loop_us = telemetry::messageUtime(e.data.data(), e.data.size(), loop_us.value_or(0));
    }
    e.timestamp_us = loop_us.value_or(kUnset);
    events_.push_back(std::move(e));
  }
  if (status != telemetry::LogStatus::kEnd) warning_ = reader.error();
  if (events_.empty() || !loop_us) {
    throw std::runtime_error(path + ": no state or sonar message on " + model.channelRegex());
  }
  // Events before the first state take its time; time never runs back.
  const auto first = std::find_if(events_.begin(), events_.end(),
                                  [](const auto& ev) { return ev.timestamp_us != kUnset; });
  for (auto it = events_.begin(); it != first; ++it) it->timestamp_us = first->timestamp_us;
  for (std::size_t i = 1; i < events_.size(); ++i) {
    events_[i].timestamp_us = std::max(events_[i].timestamp_us, events_[i - 1].timestamp_us);
  }
}

void LogReplay::feedUntil(std::int64_t t_us) {
  const std::int64_t t0 = events_.front().timestamp_us;
  while (next_ < events_.size() && events_[next_].timestamp_us - t0 <= t_us) {
    const telemetry::LogEvent& e = events_[next_++];
    model_.ingest(e.channel, e.data.data(), e.data.size());
  }
}

void LogReplay::control(const ReplayControl& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (c.speed) speed_ = *c.speed;
  if (c.seek_s) {
    const std::int64_t total = events_.back().timestamp_us - events_.front().timestamp_us;
    position_us_ = std::min(static_cast<std::int64_t>(*c.seek_s * 1e6), total);
    model_.reset();
    next_ = 0;
    feedUntil(position_us_);
    rebuilt_ = true;
  }
  if (c.play) {
    playing_ = *c.play;
    // Play at the end starts again from the beginning.
    if (playing_ && next_ >= events_.size()) {
      position_us_ = 0;
      model_.reset();
      next_ = 0;
      rebuilt_ = true;
    }
  }
}

bool LogReplay::advance(double wall_dt_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (playing_) {
    position_us_ += static_cast<std::int64_t>(wall_dt_s * speed_ * 1e6);
    feedUntil(position_us_);
    if (next_ >= events_.size()) {
      playing_ = false;
      position_us_ = events_.back().timestamp_us - events_.front().timestamp_us;
    }
  }
  const bool rebuilt = rebuilt_;
  rebuilt_ = false;
  return rebuilt;
}

double LogReplay::duration() const {
  return static_cast<double>(events_.back().timestamp_us - events_.front().timestamp_us) * 1e-6;
}

double LogReplay::position() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<double>(position_us_) * 1e-6;
}

bool LogReplay::playing() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return playing_;
}

std::string LogReplay::positionFrame() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return nlohmann::json{{"type", "replay"},
                        {"t", static_cast<double>(position_us_) * 1e-6},
                        {"duration", duration()},
                        {"playing", playing_},
                        {"speed", speed_}}
      .dump();
}

}  // namespace p3dx::view
