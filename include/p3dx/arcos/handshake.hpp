#pragma once
/// @file
/// The client's side of the ARCOS connect handshake (docs/arcos.md, "Handshake") as a pure
/// state machine: it says what to send and how long to wait, the driver does the I/O and
/// reports what arrived. SYNC0, SYNC1, SYNC2, each sent after the previous echo; a STOP before
/// every SYNC0 (a robot still in a session takes SYNC0 as a PULSE and would resume its old
/// setpoints); a SIP in reply means a stale open session: CLOSE, drain, start over; two
/// silent tries in a row: CLOSE at every baud rate; the SYNC2 reply's subclass picks the
/// conversion factors, an unknown one is refused (CLOSE).

#include <cstdint>
#include <string>
#include <vector>

#include "p3dx/arcos/packet.hpp"
#include "p3dx/arcos/sip.hpp"

namespace p3dx::arcos {

/// One thing for the driver to do; a step is a list of them, done in order.
struct HandshakeAction {
  enum class Kind {
    kSend,              ///< send `command` without argument
    kCloseAtEveryBaud,  ///< send CLOSE at each supported rate, then back to the start rate
    kDrain,             ///< read and drop for `seconds`, then forget any partial packet
    kAwait,             ///< wait up to `seconds`: each packet to onPacket(), else onTimeout()
  };
  Kind kind = Kind::kSend;
  std::uint8_t command = 0;
  double seconds = 0.0;

  bool operator==(const HandshakeAction& o) const {
    return kind == o.kind && command == o.command && seconds == o.seconds;
  }
};

class SyncHandshake {
 public:
  enum class Outcome {
    kPending,    ///< still going: do the actions
    kConnected,  ///< identity() and factors() are valid; the caller sends OPEN
    kRefused,    ///< not a P3-DX (identity() tells what); the last actions close it
    kGaveUp,     ///< no complete handshake in `attempts` tries
  };

  /// `attempts` tries (>= 1) before giving up; each reply is awaited `reply_timeout_s`.
  SyncHandshake(int attempts, double reply_timeout_s);

  /// The first actions (STOP, SYNC0, await).
  std::vector<HandshakeAction> start();
  /// A packet that arrived during an await: the next actions. None while outcome() is still
  /// kPending: not the packet awaited, keep waiting (the await's time-out still runs).
  std::vector<HandshakeAction> onPacket(const Packet& packet);
  /// The await ended without the reply: the next actions.
  std::vector<HandshakeAction> onTimeout();

  /// True between an await and the packet or time-out that ends it.
  bool waiting() const { return waiting_; }
  Outcome outcome() const { return outcome_; }
  /// The SYNC2 reply's identity (kConnected, kRefused).
  const RobotIdentity& identity() const { return identity_; }
  /// The subclass's conversion factors (kConnected).
  const ConversionFactors& factors() const { return factors_; }
  /// Stale sessions found (a SIP in reply to a SYNC) and closed so far.
  int staleSessionsClosed() const { return stale_sessions_; }
  /// Tries used so far.
  int failures() const { return failures_; }

 private:
  /// A try failed: start over at SYNC0, or give up after the last try.
  std::vector<HandshakeAction> retry(std::vector<HandshakeAction> first);
  std::vector<HandshakeAction> sendSync();
  std::vector<HandshakeAction> onSync2(const Packet& reply);

  const int attempts_;
  const double reply_timeout_s_;
  int step_ = 0;  ///< the SYNC awaited: 0, 1, 2
  int failures_ = 0;
  int silent_ = 0;  ///< tries in a row without any answer
  int stale_sessions_ = 0;
  bool waiting_ = false;
  Outcome outcome_ = Outcome::kPending;
  RobotIdentity identity_;
  ConversionFactors factors_;
};

/// How long the driver drains a stale session's SIPs after its CLOSE.
inline constexpr double kStaleDrainS = 0.2;

}  // namespace p3dx::arcos
