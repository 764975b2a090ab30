#include "p3dx/arcos/handshake.hpp"

#include <algorithm>

#include "p3dx/arcos/commands.hpp"

namespace p3dx::arcos {
namespace {

using Kind = HandshakeAction::Kind;

HandshakeAction sendCommand(std::uint8_t command) {
  return {Kind::kSend, command, 0.0};
}

}  // namespace

SyncHandshake::SyncHandshake(int attempts, double reply_timeout_s)
    : attempts_(std::max(attempts, 1)), reply_timeout_s_(reply_timeout_s) {}

std::vector<HandshakeAction> SyncHandshake::start() {
  step_ = 0;
  return sendSync();
}

std::vector<HandshakeAction> SyncHandshake::sendSync() {
  std::vector<HandshakeAction> out;
  if (step_ == 0) out.push_back(sendCommand(cmd::kStop));
  out.push_back(sendCommand(static_cast<std::uint8_t>(step_)));  // SYNCn is command n
  out.push_back({Kind::kAwait, 0, reply_timeout_s_});
  waiting_ = true;
  return out;
}

std::vector<HandshakeAction> SyncHandshake::retry(std::vector<HandshakeAction> first) {
  waiting_ = false;
  ++failures_;
  step_ = 0;
  if (failures_ >= attempts_) {
    outcome_ = Outcome::kGaveUp;
    return first;
  }
  std::vector<HandshakeAction> next = sendSync();
  first.insert(first.end(), next.begin(), next.end());
  return first;
}

std::vector<HandshakeAction> SyncHandshake::onPacket(const Packet& packet) {
  if (!waiting_) return {};
  if (pkt::isSip(packet.type)) {
    // A previous session is still open (it answered with SIPs): close it and resync.
    ++stale_sessions_;
    return retry({sendCommand(cmd::kClose), {Kind::kDrain, 0, kStaleDrainS}});
  }
  if (packet.type != step_) return {};  // not the awaited echo: keep waiting
  silent_ = 0;
  if (step_ < 2) {
    ++step_;
    return sendSync();
  }
  return onSync2(packet);
}

std::vector<HandshakeAction> SyncHandshake::onSync2(const Packet& reply) {
  waiting_ = false;
  if (!parseSync2(reply, identity_)) return retry({});
  const auto factors = factorsForSubclass(identity_.subclass);
  if (!factors) {
    outcome_ = Outcome::kRefused;
    return {sendCommand(cmd::kClose)};
  }
  factors_ = *factors;
  outcome_ = Outcome::kConnected;
  return {};
}

std::vector<HandshakeAction> SyncHandshake::onTimeout() {
  if (!waiting_) return {};
  if (++silent_ < 2) return retry({});
  // Perhaps a session at another speed: close it at every rate (as ARIA does).
  silent_ = 0;
  return retry({{Kind::kCloseAtEveryBaud, 0, 0.0}});
}

}  // namespace p3dx::arcos
