#pragma once
/// @file
/// The telemetry publisher interface (after Drake's DrakeLcmInterface): something that takes an
/// encoded message and a channel name. Implementations: LcmPublisher (real LCM), MemoryPublisher
/// (records, for tests), LogPublisher (writes an LCM log file, for `--record`), FanoutPublisher
/// (several at once).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "p3dx/telemetry/messages.hpp"

namespace p3dx::telemetry {

/// Publishes encoded LCM messages on named channels.
///
/// Not called from the control loop: the TelemetryWorker calls it from its own thread. An
/// implementation may block (a slow network, a full disk); it must not throw — report failure by
/// returning false.
class Publisher {
 public:
  virtual ~Publisher() = default;

  /// Publishes @p size bytes at @p data (an encoded LCM message, fingerprint first) on
  /// @p channel. Returns true on success, false when the message could not be sent or written.
  virtual bool publish(const std::string& channel, const void* data, std::size_t size) = 0;

  /// Publishes @p bytes on @p channel; see publish(const std::string&, const void*, std::size_t).
  bool publish(const std::string& channel, const std::vector<std::uint8_t>& bytes) {
    return publish(channel, bytes.data(), bytes.size());
  }

  /// Encodes @p msg (any lcm-gen'd type) and publishes it on @p channel. Returns false when the
  /// message cannot be encoded or published. Allocates the encoding buffer.
  template <class Msg>
  bool publishMessage(const std::string& channel, const Msg& msg) {
    std::vector<std::uint8_t> bytes;
    return encode(msg, bytes) && publish(channel, bytes.data(), bytes.size());
  }
};

}  // namespace p3dx::telemetry
