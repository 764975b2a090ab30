// libFuzzer target: the daemon's command listener (daemon/command_listener.hpp), the way a
// datagram on NAME_COMMAND reaches it, with one key listed. The first byte chooses what the
// rest is: 0..127 the bytes as received (decoding, the robot-name check, the verdicts on
// whatever signature they carry); 128..255 a command_t built from them and signed with the
// listed key before it is sent, so the fuzzer also reaches the checks after the signature (the
// sequence numbers, the time, the points of goto/mission/set_pose) and the handlers.
// Properties: no exception escapes, no crash / UB / leak, and every message is counted once.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "p3dx/auth/command_auth.hpp"
#include "p3dx/daemon/command_listener.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace {

constexpr std::int64_t kNowUs = 1'800'000'000'000'000;

struct Rig {
  Rig() : lcm("memq://"), keys(p3dx::auth::generateKeyPair()) {
    p3dx::daemon::CommandHandlers h;
    h.publish_plan = [] {};
    h.stop = [](const std::string&) {};
    h.command = [this](const p3dx::command_t&) { ++handled; };
    h.answered = [this](const p3dx::command_t&, const std::string&) { ++answered; };
    p3dx::daemon::CommandListenerOptions o;
    o.keys = {keys.public_key};
    o.plan_min_interval_s = 0.0;
    o.wall_clock_us = [] { return kNowUs; };
    listener = std::make_unique<p3dx::daemon::CommandListener>(lcm, h, o);
  }
  lcm::LCM lcm;
  p3dx::auth::KeyPair keys;
  std::unique_ptr<p3dx::daemon::CommandListener> listener;
  std::uint64_t handled = 0, answered = 0;
};

// Reads a value of @p n bytes from the input; zero when it has run out.
std::uint64_t take(const std::uint8_t*& p, std::size_t& left, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n && left > 0; ++i, --left) v = (v << 8) | *p++;
  return v;
}

double takeDouble(const std::uint8_t*& p, std::size_t& left) {
  const std::uint64_t bits = take(p, left, 8);
  double d = 0.0;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

std::vector<std::uint8_t> signedCommand(const Rig& rig, const std::uint8_t* p, std::size_t left) {
  p3dx::command_t c{};
  c.robot = "p3dx";
  c.command = static_cast<std::int8_t>(take(p, left, 1) % 10);
  c.seq = static_cast<std::int64_t>(take(p, left, 2));
  c.utime = kNowUs + static_cast<std::int64_t>(take(p, left, 4)) - 2'000'000'000;
  const std::size_t n = take(p, left, 1) % 4;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(takeDouble(p, left));
    c.y.push_back(takeDouble(p, left));
    c.theta.push_back(takeDouble(p, left));
  }
  c.n = static_cast<std::int32_t>(n);
  c.std_xy = takeDouble(p, left);
  c.std_theta = takeDouble(p, left);
  c.reason.assign(reinterpret_cast<const char*>(p), left);
  for (char& ch : c.reason) {
    if (ch == 0) ch = ' ';  // an LCM string is NUL-terminated text
  }
  c.sig_len = 0;
  p3dx::auth::sign(c, rig.keys.secret_key);
  return p3dx::telemetry::encode(c);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Rig rig;
  if (size < 1) return 0;
  std::vector<std::uint8_t> bytes;
  if (data[0] < 128) {
    bytes.assign(data + 1, data + size);
  } else {
    bytes = signedCommand(rig, data + 1, size - 1);
  }
  const std::uint64_t before = rig.listener->stats().received;
  rig.lcm.publish(p3dx::telemetry::kCommandChannel, bytes.data(),
                  static_cast<unsigned>(bytes.size()));
  rig.listener->handlePending();
  if (rig.listener->stats().received != before + 1) std::abort();
  return 0;
}
