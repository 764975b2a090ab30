#include "p3dx/telemetry/messages.hpp"

namespace p3dx::telemetry {

namespace {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace

const char* defaultChannel(const Message& message) noexcept {
  return std::visit(Overloaded{[](const p3dx::state_t&) { return kStateChannel; },
                               [](const p3dx::sonar_t&) { return kSonarChannel; },
                               [](const p3dx::plan_t&) { return kPlanChannel; },
                               [](const p3dx::status_t&) { return kStatusChannel; }},
                    message);
}

bool encode(const Message& message, std::vector<std::uint8_t>& out) {
  return std::visit([&out](const auto& msg) { return encode(msg, out); }, message);
}

std::int64_t fingerprintOf(const void* data, std::size_t size) noexcept {
  if (size < 8) return 0;
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<std::int64_t>(v);
}

namespace {

// Big-endian int32 at byte @p at; false when it is not inside the buffer.
bool readInt32(const std::uint8_t* p, std::size_t size, std::size_t at, std::int64_t& out) {
  if (at + 4 > size) return false;
  const std::uint32_t u = (std::uint32_t{p[at]} << 24) | (std::uint32_t{p[at + 1]} << 16) |
                          (std::uint32_t{p[at + 2]} << 8) | std::uint32_t{p[at + 3]};
  out = static_cast<std::int32_t>(u);
  return true;
}

}  // namespace

bool plausibleLengths(const p3dx::plan_t& /*tag*/, const void* data, std::size_t size) noexcept {
  // Layout (lcmtypes/plan_t.lcm): fingerprint 8, utime 8, n 4, seven double[n], n_waypoints 4,
  // two double[n_waypoints]. Each count must fit in the bytes that follow it.
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::int64_t n = 0;
  if (!readInt32(p, size, 16, n) || n < 0) return false;
  const std::size_t after_samples = 20 + static_cast<std::size_t>(n) * 7 * sizeof(double);
  if (after_samples > size) return false;
  std::int64_t n_waypoints = 0;
  if (!readInt32(p, size, after_samples, n_waypoints) || n_waypoints < 0) return false;
  return after_samples + 4 + static_cast<std::size_t>(n_waypoints) * 2 * sizeof(double) <= size;
}

namespace {

// A string whose length field (including the terminating NUL, as LCM encodes it) is at
// @p at, followed by @p fixed_after bytes of fixed-size fields.
bool plausibleString(const void* data, std::size_t size, std::size_t at,
                     std::size_t fixed_after) noexcept {
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::int64_t len = 0;
  if (!readInt32(p, size, at, len) || len < 1) return false;
  const std::size_t begin = at + 4;
  const std::size_t end = begin + static_cast<std::size_t>(len);  // one past the NUL
  if (end + fixed_after > size) return false;
  // LCM strings are NUL-terminated text: a NUL inside, or none at the end, is not one (and
  // would not encode back to the same bytes).
  for (std::size_t i = begin; i + 1 < end; ++i) {
    if (p[i] == 0) return false;
  }
  return p[end - 1] == 0;
}

}  // namespace

bool plausibleLengths(const p3dx::command_t& /*tag*/, const void* data, std::size_t size) noexcept {
  // lcmtypes/command_t.lcm: fingerprint 8, utime 8, command 1, reason (string), nothing after.
  return plausibleString(data, size, 17, 0);
}

bool plausibleLengths(const p3dx::status_t& /*tag*/, const void* data, std::size_t size) noexcept {
  // lcmtypes/status_t.lcm: fingerprint 8, utime 8, mode 1, fault (string), then fixed-size
  // fields, which the decoder itself checks against the bytes left.
  return plausibleString(data, size, 17, 0);
}

const char* modeName(std::int8_t mode) noexcept {
  switch (mode) {
    case p3dx::status_t::MODE_IDLE:
      return "idle";
    case p3dx::status_t::MODE_TRACKING:
      return "tracking";
    case p3dx::status_t::MODE_STOPPED:
      return "stopped";
    case p3dx::status_t::MODE_DONE:
      return "done";
    case p3dx::status_t::MODE_FAULT:
      return "fault";
    default:
      return "unknown";
  }
}

}  // namespace p3dx::telemetry
