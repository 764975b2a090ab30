#pragma once
/// @file
/// What a page may send to p3view over its WebSocket (docs/view.md, "From the page"): a command
/// for the robot, or a control of the log replay. Text in, plain structs out; nothing is sent.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "p3dx/command_t.hpp"

namespace p3dx::view {

/// A bad message from a page; what() is a short reason the page shows.
class PageMessageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Controls of the replay; each field present changes that setting only.
struct ReplayControl {
  std::optional<bool> play;      ///< play (true) or pause (false)
  std::optional<double> speed;   ///< 0.1 .. 100 times real time
  std::optional<double> seek_s;  ///< go to this time from the log's start, s
};

/// One message from a page.
struct PageMessage {
  enum class Kind { kCommand, kReplay } kind = Kind::kCommand;
  /// kCommand: unsigned, `seq` = `utime` = the time given; the caller signs it (p3dx::auth).
  p3dx::command_t command{};
  ReplayControl replay;  ///< kReplay
};

/// Parses `{"type":"command","command":"goto","x":X,"y":Y,"theta":T|null,"robot":NAME}` (also
/// "pause", "resume", "cancel", "stop" without points) or
/// `{"type":"replay","play":B,"speed":S,"seek":T}` into a message at @p now_us (us since the
/// Unix epoch). A command is addressed to its `robot`, which must be one of @p robots (the
/// robots the page shows); without one, to the first of them.
/// @throws PageMessageError: not JSON, an unknown type or command, a missing or non-finite
/// coordinate, a speed out of range, a robot not in @p robots.
PageMessage parsePageMessage(const std::string& text, const std::vector<std::string>& robots,
                             std::int64_t now_us);

/// The frame that tells a page why its message was refused: `{"type":"error","error":...}`.
std::string errorFrame(const std::string& why);

}  // namespace p3dx::view
