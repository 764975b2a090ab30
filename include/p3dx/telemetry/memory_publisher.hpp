#pragma once
/// @file
/// A publisher that records every message in memory, for tests.

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "p3dx/telemetry/publisher.hpp"

namespace p3dx::telemetry {

/// One recorded publish.
struct RecordedMessage {
  std::string channel;              ///< channel it was published on
  std::vector<std::uint8_t> bytes;  ///< the encoded message
};

/// Records every publish (thread-safe: publish from the worker thread, read from the test).
/// Unbounded: for tests only.
class MemoryPublisher final : public Publisher {
 public:
  /// Records the message; returns false (and records nothing) while setFailing(true).
  bool publish(const std::string& channel, const void* data, std::size_t size) override;
  using Publisher::publish;

  /// Makes the following publishes fail (return false) or succeed again: failure injection.
  void setFailing(bool failing);

  /// A copy of everything recorded so far, in publish order.
  std::vector<RecordedMessage> messages() const;

  /// Number of messages recorded on @p channel.
  std::size_t count(const std::string& channel) const;

  /// Number of messages recorded on every channel.
  std::size_t size() const;

  /// Decodes every message recorded on @p channel as Msg (messages that do not decode are
  /// skipped), in publish order.
  template <class Msg>
  std::vector<Msg> decoded(const std::string& channel) const {
    std::vector<Msg> out;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& m : messages_) {
      Msg msg{};
      if (m.channel == channel && decode(m.bytes, msg)) out.push_back(msg);
    }
    return out;
  }

  /// Forgets everything recorded.
  void clear();

 private:
  mutable std::mutex mutex_;
  std::vector<RecordedMessage> messages_;
  bool failing_ = false;
};

}  // namespace p3dx::telemetry
