#pragma once
/// @file
/// Progress lines for a person (stdout, journald) while a service tracks: about every
/// `period_s` of the loop's clock, one line with the progress, the pose, the speed, the nearest
/// sonar echo, the localization's spread and the mode. It is a telemetry::Publisher fed by the
/// telemetry thread (never the loop's), decoding the daemon's own state, sonar and status.

#include <cstdint>
#include <string>

#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/publisher.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace p3dx::daemon {

class LineSink;

class ProgressLines final : public telemetry::Publisher {
 public:
  /// @p channels: the daemon's own; @p lines must outlive this publisher.
  ProgressLines(const telemetry::Channels& channels, double period_s, LineSink& lines);

  /// Takes note of the daemon's state, sonar and status; prints when a line is due. Never fails.
  bool publish(const std::string& channel, const void* data, std::size_t size) override;

  /// The line for the latest state, sonar and status (for tests).
  std::string line() const;

 private:
  telemetry::Channels channels_;
  double period_s_;
  LineSink& lines_;
  p3dx::state_t state_{};
  p3dx::status_t status_{};
  double nearest_m_ = -1.0;  // nearest sonar echo; < 0: none yet
  bool have_state_ = false;
  double next_s_ = -1.0;  // loop-clock time of the next line; < 0: at the next tracking state
};

}  // namespace p3dx::daemon
