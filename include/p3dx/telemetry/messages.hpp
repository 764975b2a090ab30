#pragma once
/// @file
/// The telemetry messages: the lcm-gen'd types of lcmtypes/*.lcm (package p3dx, so the C++ types
/// are p3dx::state_t, p3dx::sonar_t, p3dx::plan_t, p3dx::status_t), their channel names, a
/// variant that holds any of them, and encode/decode helpers.

#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "p3dx/avoidance_t.hpp"  // generated from lcmtypes/avoidance_t.lcm
#include "p3dx/command_t.hpp"    // generated from lcmtypes/command_t.lcm (received, not published)
#include "p3dx/particles_t.hpp"  // generated from lcmtypes/particles_t.lcm
#include "p3dx/plan_t.hpp"       // generated at build time from lcmtypes/plan_t.lcm
#include "p3dx/reply_t.hpp"      // generated from lcmtypes/reply_t.lcm
#include "p3dx/sim_truth_t.hpp"  // generated from lcmtypes/sim_truth_t.lcm (simulation only)
#include "p3dx/sonar_t.hpp"      // generated from lcmtypes/sonar_t.lcm
#include "p3dx/state_t.hpp"      // generated from lcmtypes/state_t.lcm
#include "p3dx/status_t.hpp"     // generated from lcmtypes/status_t.lcm

namespace p3dx::telemetry {

/// Channel of p3dx::state_t (one a control cycle).
inline constexpr const char* kStateChannel = "P3DX_STATE";
/// Channel of p3dx::sonar_t.
inline constexpr const char* kSonarChannel = "P3DX_SONAR";
/// Channel of p3dx::plan_t (at start and on request).
inline constexpr const char* kPlanChannel = "P3DX_PLAN";
/// Channel of p3dx::status_t.
inline constexpr const char* kStatusChannel = "P3DX_STATUS";
/// Channel of p3dx::command_t: requests to the daemon (it subscribes; it never publishes there).
inline constexpr const char* kCommandChannel = "P3DX_COMMAND";
/// Channel of p3dx::reply_t: the daemon's answers to commands.
inline constexpr const char* kReplyChannel = "P3DX_REPLY";
/// Channel of p3dx::avoidance_t: the stop zone, the local layer and the detour (low rate).
inline constexpr const char* kAvoidanceChannel = "P3DX_AVOIDANCE";
/// Channel of p3dx::sim_truth_t: SIMULATION TRUTH, the simulator's people and obstacles
/// (driver sim only; a real robot never publishes it).
inline constexpr const char* kSimTruthChannel = "P3DX_SIM_TRUTH";
/// Channel of p3dx::particles_t: the particle filter's belief, thinned (low rate).
inline constexpr const char* kParticlesChannel = "P3DX_PARTICLES";
// These are the channels of the robot named "p3dx" (the default); robot_channels.hpp names
// those of any robot.

/// Default LCM URL: UDP multicast with ttl=0, so nothing leaves the host.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

/// Any telemetry message: the snapshot the control loop hands to the TelemetryWorker.
using Message =
    std::variant<p3dx::state_t, p3dx::sonar_t, p3dx::plan_t, p3dx::status_t, p3dx::reply_t,
                 p3dx::avoidance_t, p3dx::sim_truth_t, p3dx::particles_t>;

/// The default channel of the message held by @p message (kStateChannel for a state_t, ...).
const char* defaultChannel(const Message& message) noexcept;

/// Encodes @p msg (any lcm-gen'd type) into @p out (resized to the encoded size).
/// Returns false when the message cannot be encoded (e.g. an array length field that is
/// negative). Allocates only when @p out is too small. Does not throw except std::bad_alloc.
template <class Msg>
bool encode(const Msg& msg, std::vector<std::uint8_t>& out) {
  const int size = msg.getEncodedSize();
  if (size < 0) return false;
  out.resize(static_cast<std::size_t>(size));
  return msg.encode(out.data(), 0, size) == size;
}

/// Encodes @p msg; an empty vector when it cannot be encoded.
template <class Msg>
std::vector<std::uint8_t> encode(const Msg& msg) {
  std::vector<std::uint8_t> out;
  if (!encode(msg, out)) out.clear();
  return out;
}

/// Encodes whichever message @p message holds. Returns false when it cannot be encoded.
bool encode(const Message& message, std::vector<std::uint8_t>& out);

/// True when the array and string length fields of the encoded message at @p data could
/// describe a message of @p size bytes. lcm-gen's decoders resize their vectors to the
/// length field before they check it against the bytes left, so a datagram claiming 2^31
/// samples would allocate gigabytes; this check runs first. Types without variable-length
/// fields always pass.
bool plausibleLengths(const p3dx::plan_t& /*tag*/, const void* data, std::size_t size) noexcept;
/// The same for the string of a command_t; lcm-gen's decoder computes `length - 1` in int,
/// which for INT32_MIN wraps to a 2 GB read past the buffer.
bool plausibleLengths(const p3dx::command_t& /*tag*/, const void* data, std::size_t size) noexcept;
/// The same for the strings of a status_t.
bool plausibleLengths(const p3dx::status_t& /*tag*/, const void* data, std::size_t size) noexcept;
/// The same for the strings of a reply_t.
bool plausibleLengths(const p3dx::reply_t& /*tag*/, const void* data, std::size_t size) noexcept;
/// The same for the arrays of an avoidance_t.
bool plausibleLengths(const p3dx::avoidance_t& /*tag*/, const void* data,
                      std::size_t size) noexcept;
/// The same for the arrays of a sim_truth_t.
bool plausibleLengths(const p3dx::sim_truth_t& /*tag*/, const void* data,
                      std::size_t size) noexcept;
/// The same for the arrays of a particles_t.
bool plausibleLengths(const p3dx::particles_t& /*tag*/, const void* data,
                      std::size_t size) noexcept;
template <class Msg>
bool plausibleLengths(const Msg& /*tag*/, const void* /*data*/, std::size_t /*size*/) noexcept {
  return true;
}

/// Decodes @p size bytes at @p data into @p msg. Returns false when the bytes are not a
/// complete, well-formed message of type Msg (wrong fingerprint, truncated, a length field
/// that is negative, zero for a string or larger than the bytes). Never throws: every
/// decoder of network and file input goes through here, and lcm-gen's own decode throws
/// std::length_error on a string length of 0 or below.
template <class Msg>
bool decode(const void* data, std::size_t size, Msg& msg) noexcept {
  if (data == nullptr || size > static_cast<std::size_t>(INT32_MAX)) return false;
  if (!plausibleLengths(msg, data, size)) return false;
  try {
    return msg.decode(data, 0, static_cast<int>(size)) >= 0;
  } catch (...) {
    return false;  // std::length_error, std::bad_alloc: a malformed message, not ours to die of
  }
}

/// Decodes @p bytes into @p msg; see decode(const void*, std::size_t, Msg&).
template <class Msg>
bool decode(const std::vector<std::uint8_t>& bytes, Msg& msg) {
  return decode(bytes.data(), bytes.size(), msg);
}

/// The 8-byte fingerprint at the start of an encoded LCM message (big-endian), or 0 when
/// @p size < 8.
std::int64_t fingerprintOf(const void* data, std::size_t size) noexcept;

/// Human name of a status_t mode ("idle", "tracking", "stopped", "done", "fault", "planning",
/// "paused", "waiting", "unknown").
const char* modeName(std::int8_t mode) noexcept;

/// Name of a command_t code as p3cmd spells it ("goto", "set_pose", ...; "unknown").
const char* commandName(std::int8_t command) noexcept;

/// Name of a reply_t result ("accepted", "rejected", "done", "failed", "unknown").
const char* replyResultName(std::int8_t result) noexcept;

}  // namespace p3dx::telemetry
