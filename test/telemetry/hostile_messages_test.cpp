// Datagrams an attacker or a broken sender can put on an LCM channel: every decoder must say
// "does not decode" and go on. Before this, a command_t with a string length of 0 made the
// generated decode throw std::length_error through LCM's C dispatch and abort the daemon.
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "p3dx/telemetry/lcm_subscriber.hpp"
#include "p3dx/telemetry/message_json.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace p3dx::telemetry {
namespace {

void putInt32(std::vector<std::uint8_t>& bytes, std::size_t at, std::int32_t value) {
  const auto u = static_cast<std::uint32_t>(value);
  bytes.at(at) = static_cast<std::uint8_t>(u >> 24);
  bytes.at(at + 1) = static_cast<std::uint8_t>(u >> 16);
  bytes.at(at + 2) = static_cast<std::uint8_t>(u >> 8);
  bytes.at(at + 3) = static_cast<std::uint8_t>(u);
}

// A command_t whose string length field (after fingerprint 8, utime 8, command 1) is @p len.
std::vector<std::uint8_t> commandWithStringLength(std::int32_t len) {
  p3dx::command_t cmd{};
  cmd.command = p3dx::command_t::CMD_STOP;
  cmd.reason = "abc";
  std::vector<std::uint8_t> bytes = encode(cmd);
  putInt32(bytes, 17, len);
  return bytes;
}

TEST(HostileMessages, CommandWithZeroOrNegativeStringLengthDoesNotDecode) {
  for (const std::int32_t len : {0, -1, -100, INT32_MIN, INT32_MAX}) {
    const std::vector<std::uint8_t> bytes = commandWithStringLength(len);
    p3dx::command_t cmd{};
    EXPECT_FALSE(decode(bytes, cmd)) << "string length " << len;
    DecodedMessage fields;
    EXPECT_FALSE(decodeFields(bytes.data(), bytes.size(), fields)) << "string length " << len;
  }
}

TEST(HostileMessages, PlanWithAHugeOrNegativeSampleCountIsRejectedBeforeAllocating) {
  p3dx::plan_t plan{};
  plan.n = 2;
  plan.t = plan.x = plan.y = plan.theta = plan.v = plan.omega = plan.s = {0.0, 1.0};
  plan.n_waypoints = 1;
  plan.waypoint_x = plan.waypoint_y = {0.0};
  const std::vector<std::uint8_t> good = encode(plan);
  p3dx::plan_t out{};
  ASSERT_TRUE(decode(good, out));

  for (const std::int32_t n : {INT32_MAX, -1, INT32_MIN, 3}) {
    std::vector<std::uint8_t> bad = good;
    putInt32(bad, 16, n);  // after fingerprint 8 and utime 8
    EXPECT_FALSE(decode(bad, out)) << "n = " << n;
  }
  std::vector<std::uint8_t> bad = good;
  putInt32(bad, 20 + 2 * 7 * 8, INT32_MAX);  // n_waypoints
  EXPECT_FALSE(decode(bad, out));
  putInt32(bad, 20 + 2 * 7 * 8, -5);
  EXPECT_FALSE(decode(bad, out));
}

// A valid fingerprint of each type followed by random bytes, many times: never throws, and
// whatever decodes re-encodes (the decoder accepted a complete message, not half of one).
template <class Msg>
void fuzzAfterFingerprint(std::mt19937& rng) {
  const std::int64_t hash = Msg::getHash();
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 400);
  for (int i = 0; i < 3000; ++i) {
    std::vector<std::uint8_t> bytes(8 + static_cast<std::size_t>(length(rng)));
    for (int k = 0; k < 8; ++k) bytes[k] = static_cast<std::uint8_t>(hash >> (56 - 8 * k));
    for (std::size_t k = 8; k < bytes.size(); ++k) bytes[k] = static_cast<std::uint8_t>(byte(rng));
    // Small length fields are the interesting ones: put a few in.
    if (bytes.size() >= 24 && i % 2 == 0) putInt32(bytes, 16 + (i % 3), (i % 7) - 3);
    Msg msg{};
    bool ok = false;
    EXPECT_NO_THROW(ok = decode(bytes, msg));
    if (ok) {
      std::vector<std::uint8_t> again;
      EXPECT_TRUE(encode(msg, again));
    }
    DecodedMessage fields;
    EXPECT_NO_THROW(decodeFields(bytes.data(), bytes.size(), fields));
  }
}

TEST(HostileMessages, RandomBytesAfterAValidFingerprintNeverThrow) {
  std::mt19937 rng(42);
  fuzzAfterFingerprint<p3dx::command_t>(rng);
  fuzzAfterFingerprint<p3dx::status_t>(rng);
  fuzzAfterFingerprint<p3dx::plan_t>(rng);
  fuzzAfterFingerprint<p3dx::state_t>(rng);
  fuzzAfterFingerprint<p3dx::sonar_t>(rng);
  fuzzAfterFingerprint<p3dx::avoidance_t>(rng);
  fuzzAfterFingerprint<p3dx::sim_truth_t>(rng);
  fuzzAfterFingerprint<p3dx::particles_t>(rng);
}

TEST(HostileMessages, AThrowingHandlerLosesOneMessageNotTheProcess) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  int delivered = 0;
  LcmSubscription sub(
      lcm, "CH",
      [&delivered](const std::string&, const void* data, std::size_t size, std::int64_t) {
        ++delivered;
        if (size == 1 && *static_cast<const std::uint8_t*>(data) == 0xFF) {
          throw std::runtime_error("handler failed");
        }
      });
  const std::uint8_t bad = 0xFF;
  const std::uint8_t good = 0x01;
  lcm.publish("CH", &bad, 1);
  lcm.publish("CH", &good, 1);
  while (lcm.handleTimeout(0) > 0) {
  }
  EXPECT_EQ(delivered, 2);
  EXPECT_EQ(sub.handlerErrors(), 1);
}

}  // namespace
}  // namespace p3dx::telemetry
