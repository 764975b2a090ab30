#pragma once
/// @file
/// Replays a recorded LCM log (`p3dxd --record`, `lcm-logger`) into the models of a ViewFleet, with
/// play, pause, speed and seek (docs/view.md, "Replay"). Time is the log's own event timestamps.

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/view/page_message.hpp"
#include "p3dx/view/view_fleet.hpp"

namespace p3dx::view {

/// Thread-safe: the replay thread advances, the server's thread controls.
class LogReplay {
 public:
  /// Reads the events of @p path on @p fleet's channels. A truncated or corrupt log keeps
  /// what was read (warning() says where). @throws std::runtime_error naming the file when it
  /// cannot be read or holds none of the robots' messages.
  LogReplay(const std::string& path, ViewFleet& fleet);

  /// Applies a page's control. A seek re-feeds the model from the start up to that time.
  void control(const ReplayControl& c);

  /// When playing, moves on by @p wall_dt_s x speed and feeds the model the events passed;
  /// pauses at the end. Returns true when the model was rebuilt (a seek): resend snapshots.
  bool advance(double wall_dt_s);

  double duration() const;  ///< s, first to last event
  double position() const;  ///< s from the first event
  bool playing() const;
  const std::string& warning() const noexcept { return warning_; }

  /// `{"type":"replay","t":..,"duration":..,"playing":..,"speed":..}`.
  std::string positionFrame() const;

 private:
  void feedUntil(std::int64_t t_us);  // locked by the caller

  ViewFleet& model_;
  std::vector<telemetry::LogEvent> events_;
  std::string warning_;
  mutable std::mutex mutex_;
  std::size_t next_ = 0;
  std::int64_t position_us_ = 0;  // from the first event
  bool playing_ = true;
  double speed_ = 1.0;
  bool rebuilt_ = false;
};

}  // namespace p3dx::view
