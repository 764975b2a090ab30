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
