// The client's SYNC handshake as a pure state machine: what it sends and awaits for each reply,
// a stale session, silent tries, giving up, and the subclass check.
#include "p3dx/arcos/handshake.hpp"

#include <gtest/gtest.h>

#include "p3dx/arcos/commands.hpp"

namespace p3dx::arcos {
namespace {

using Kind = HandshakeAction::Kind;
using Outcome = SyncHandshake::Outcome;

HandshakeAction sendOf(std::uint8_t command) {
  return {Kind::kSend, command, 0.0};
}
HandshakeAction await(double s) {
  return {Kind::kAwait, 0, s};
}
using Actions = std::vector<HandshakeAction>;

Packet sync2Reply(const char* subclass) {
  return makeSync2({"robbie", "Pioneer", subclass});
}

TEST(SyncHandshake, EachSyncFollowsTheEchoOfThePreviousOne) {
  SyncHandshake hs(8, 1.0);
  EXPECT_EQ(hs.start(), (Actions{sendOf(cmd::kStop), sendOf(cmd::kSync0), await(1.0)}));
  EXPECT_TRUE(hs.onPacket(Packet{pkt::kSync1Echo, {}}).empty());  // not the one awaited
  EXPECT_EQ(hs.onPacket(Packet{pkt::kSync0Echo, {}}), (Actions{sendOf(cmd::kSync1), await(1.0)}));
  EXPECT_EQ(hs.onPacket(Packet{pkt::kSync1Echo, {}}), (Actions{sendOf(cmd::kSync2), await(1.0)}));
  EXPECT_TRUE(hs.onPacket(sync2Reply("P3DX-SH")).empty());
  EXPECT_EQ(hs.outcome(), Outcome::kConnected);
  EXPECT_EQ(hs.identity().name, "robbie");
  EXPECT_DOUBLE_EQ(hs.factors().dist_mm_per_unit, 1.0);
  EXPECT_EQ(hs.failures(), 0);
}

TEST(SyncHandshake, TheOlderP3dxGetsItsOwnDistanceFactor) {
  SyncHandshake hs(8, 1.0);
  hs.start();
  hs.onPacket(Packet{pkt::kSync0Echo, {}});
  hs.onPacket(Packet{pkt::kSync1Echo, {}});
  hs.onPacket(sync2Reply("p3dx"));
  ASSERT_EQ(hs.outcome(), Outcome::kConnected);
  EXPECT_DOUBLE_EQ(hs.factors().dist_mm_per_unit, 0.485);
}

TEST(SyncHandshake, ASipInReplyClosesTheStaleSessionAndStartsOver) {
  SyncHandshake hs(8, 0.5);
  hs.start();
  hs.onPacket(Packet{pkt::kSync0Echo, {}});
  const Actions a = hs.onPacket(Packet{pkt::kSipStopped, {}});
  EXPECT_EQ(a, (Actions{sendOf(cmd::kClose),
                        {Kind::kDrain, 0, kStaleDrainS},
                        sendOf(cmd::kStop),
                        sendOf(cmd::kSync0),
                        await(0.5)}));
  EXPECT_EQ(hs.staleSessionsClosed(), 1);
  EXPECT_EQ(hs.failures(), 1);
  EXPECT_EQ(hs.outcome(), Outcome::kPending);
}

TEST(SyncHandshake, TwoSilentTriesCloseAtEveryBaudAndTheLastTryGivesUp) {
  SyncHandshake hs(3, 0.1);
  hs.start();
  EXPECT_EQ(hs.onTimeout(), (Actions{sendOf(cmd::kStop), sendOf(cmd::kSync0), await(0.1)}));
  EXPECT_EQ(
      hs.onTimeout(),
      (Actions{
          {Kind::kCloseAtEveryBaud, 0, 0.0}, sendOf(cmd::kStop), sendOf(cmd::kSync0), await(0.1)}));
  EXPECT_EQ(hs.outcome(), Outcome::kPending);
  EXPECT_TRUE(hs.onTimeout().empty());
  EXPECT_EQ(hs.outcome(), Outcome::kGaveUp);
  EXPECT_EQ(hs.failures(), 3);
  EXPECT_TRUE(hs.onTimeout().empty());  // nothing more once finished
}

TEST(SyncHandshake, AnUnknownSubclassIsRefusedAndClosed) {
  SyncHandshake hs(8, 1.0);
  hs.start();
  hs.onPacket(Packet{pkt::kSync0Echo, {}});
  hs.onPacket(Packet{pkt::kSync1Echo, {}});
  EXPECT_EQ(hs.onPacket(sync2Reply("box")), (Actions{sendOf(cmd::kClose)}));
  EXPECT_EQ(hs.outcome(), Outcome::kRefused);
  EXPECT_EQ(hs.identity().subclass, "box");
}

TEST(SyncHandshake, AMalformedSync2ReplyCostsATry) {
  SyncHandshake hs(8, 1.0);
  hs.start();
  hs.onPacket(Packet{pkt::kSync0Echo, {}});
  hs.onPacket(Packet{pkt::kSync1Echo, {}});
  const Actions a = hs.onPacket(Packet{pkt::kSync2Reply, {'x', 0}});  // one string of three
  EXPECT_EQ(a, (Actions{sendOf(cmd::kStop), sendOf(cmd::kSync0), await(1.0)}));
  EXPECT_EQ(hs.failures(), 1);
}

}  // namespace
}  // namespace p3dx::arcos
