#pragma once
/// @file
/// Several robots on one page (docs/view.md, "Several robots"): one ViewModel per robot name
/// (`robot.name` of each daemon on the network), each message routed to the model of its
/// channel's robot, the frames of all of them.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "p3dx/view/view_model.hpp"

namespace p3dx::view {

/// The models of the robots a page shows. Thread-safe as ViewModel is.
class ViewFleet {
 public:
  /// @throws std::invalid_argument: no robot, a bad robot name, a name given twice.
  explicit ViewFleet(const std::vector<std::string>& robots, ViewModelOptions options = {});

  /// The robots' names, in the order given.
  const std::vector<std::string>& robots() const noexcept { return robots_; }

  /// True when @p robot is one of them.
  bool has(const std::string& robot) const;

  /// Every robot's channels, as one LCM subscription regex: (ALPHA|BETA)_(STATE|...).
  std::string channelRegex() const;

  /// Gives the message to the model of its channel's robot. False when no robot's channel.
  bool ingest(const std::string& channel, const void* data, std::size_t size);

  /// The frames due now, of every robot (ViewModel::due).
  std::vector<std::string> due(std::int64_t now_us);

  /// A new page's frames: hello, then each robot's snapshot in the robots' order.
  std::vector<std::string> snapshot(const ViewHello& hello) const;

  /// Forgets everything received.
  void reset();

  /// Undecodable messages on the robots' channels.
  std::int64_t badMessages() const;

 private:
  std::vector<std::string> robots_;
  std::vector<std::unique_ptr<ViewModel>> models_;
};

}  // namespace p3dx::view
