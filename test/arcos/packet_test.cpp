#include "p3dx/arcos/packet.hpp"

#include <gtest/gtest.h>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/sip.hpp"

namespace p3dx::arcos {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(PacketCodec, WorkedExamplesOfTheReference) {
  EXPECT_EQ(encodeCommand(cmd::kSync0), (Bytes{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00}));
  EXPECT_EQ(encodeCommand(cmd::kSync1), (Bytes{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01}));
  EXPECT_EQ(encodeCommand(cmd::kSync2), (Bytes{0xFA, 0xFB, 0x03, 0x02, 0x00, 0x02}));
  EXPECT_EQ(encodeCommand(cmd::kEnable, 1),
            (Bytes{0xFA, 0xFB, 0x06, 0x04, 0x3B, 0x01, 0x00, 0x05, 0x3B}));
  EXPECT_EQ(encodeCommand(cmd::kVel, 200),
            (Bytes{0xFA, 0xFB, 0x06, 0x0B, 0x3B, 0xC8, 0x00, 0xD3, 0x3B}));
  EXPECT_EQ(encodeCommand(cmd::kVel, -200),
            (Bytes{0xFA, 0xFB, 0x06, 0x0B, 0x1B, 0xC8, 0x00, 0xD3, 0x1B}));
  EXPECT_EQ(encodeCommand(cmd::kRVel, -30),
            (Bytes{0xFA, 0xFB, 0x06, 0x15, 0x1B, 0x1E, 0x00, 0x33, 0x1B}));
  EXPECT_EQ(encodeCommand(cmd::kSonar, 1),
            (Bytes{0xFA, 0xFB, 0x06, 0x1C, 0x3B, 0x01, 0x00, 0x1D, 0x3B}));
  EXPECT_EQ(encodeCommand(cmd::kConfig, 1),
            (Bytes{0xFA, 0xFB, 0x06, 0x12, 0x3B, 0x01, 0x00, 0x13, 0x3B}));
  EXPECT_EQ(encodeCommand(cmd::kOpen, 1),
            (Bytes{0xFA, 0xFB, 0x06, 0x01, 0x3B, 0x01, 0x00, 0x02, 0x3B}));
  EXPECT_EQ(encodeCommand(cmd::kStop), (Bytes{0xFA, 0xFB, 0x03, 0x1D, 0x00, 0x1D}));
}

TEST(PacketCodec, Vel2WithANegativeWheelAsAriaSendsIt) {
  // left -10, right +10 packed (left << 8) | (right & 0xFF) into a signed short.
  const int packed = static_cast<std::int16_t>((static_cast<std::uint8_t>(-10) << 8) | 10);
  EXPECT_EQ(encodeCommand(cmd::kVel2, packed),
            (Bytes{0xFA, 0xFB, 0x06, 0x20, 0x1B, 0xF6, 0x09, 0x16, 0x24}));
  // And the decoder recovers both wheels from ARIA's and Player's encodings.
  for (const Bytes& wire : {Bytes{0xFA, 0xFB, 0x06, 0x20, 0x1B, 0xF6, 0x09, 0x16, 0x24},
                            Bytes{0xFA, 0xFB, 0x06, 0x20, 0x3B, 0x0A, 0xF6, 0x2B, 0x31}}) {
    PacketReceiver rx;
    std::vector<Packet> out;
    rx.feed(wire.data(), wire.size(), out);
    ASSERT_EQ(out.size(), 1u);
    const CommandArg arg = decodeArg(out[0]);
    ASSERT_EQ(arg.kind, CommandArg::Kind::kInt);
    const int u = arg.value & 0xFFFF;
    EXPECT_EQ(static_cast<std::int8_t>(u & 0xFF), 10);
    EXPECT_EQ(static_cast<std::int8_t>(u >> 8), -10);
  }
}

TEST(PacketCodec, StringArgumentHasALengthPrefix) {
  const Bytes b = encodeCommandString(cmd::kPolling, std::string("\x01\x02\x03", 3));
  ASSERT_EQ(b.size(), 3u + 1 + 2 + 3 + 2);
  EXPECT_EQ(b[2], 8);  // type + 0x2B + N + 3 bytes + checksum
  EXPECT_EQ(b[4], kArgString);
  EXPECT_EQ(b[5], 3);
  PacketReceiver rx;
  std::vector<Packet> out;
  rx.feed(b.data(), b.size(), out);
  ASSERT_EQ(out.size(), 1u);
  const CommandArg arg = decodeArg(out[0]);
  EXPECT_EQ(arg.kind, CommandArg::Kind::kString);
  EXPECT_EQ(arg.text, std::string("\x01\x02\x03", 3));
  EXPECT_THROW(encodeCommandString(cmd::kPolling, std::string(kMaxStringArg + 1, 'x')),
               std::length_error);
}

TEST(PacketCodec, LenientArgumentDecoding) {
  // SETO as ROS p2os sends it: FA FB 04 07 3B 07 3B (a bare type byte).
  const Bytes seto{0xFA, 0xFB, 0x04, 0x07, 0x3B, 0x07, 0x3B};
  PacketReceiver rx;
  std::vector<Packet> out;
  rx.feed(seto.data(), seto.size(), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].type, cmd::kSetO);
  EXPECT_EQ(decodeArg(out[0]).kind, CommandArg::Kind::kNone);
}

// A 33-byte SIP (docs/arcos.md, "Checksum"): odd length, so the last byte is XORed into the
// checksum.
const Bytes kOddSip{0xFA, 0xFB, 0x23, 0x32, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                    0x00, 0x82, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x01, 0x03, 0xD2, 0x04,
                    0x00, 0x00, 0x00, 0xFF, 0xFF, 0x82, 0x00, 0x00, 0x00, 0x00, 0xBD, 0x54};

TEST(PacketCodec, OddLengthSipEncodesByteForByte) {
  Sip s;
  s.type = 0x32;
  s.battery = 130;
  s.flags = 1;
  s.sonar_count = 1;
  s.sonar[0] = {3, 1234};
  s.digin = 0xFF;
  s.digout = 0xFF;
  s.battery_x10 = 130;
  EXPECT_EQ(encodePacket(makeSip(s)), kOddSip);
  EXPECT_EQ(checksum(&kOddSip[3], 33), 0xBD54);
}

TEST(PacketReceiver, DeliversTheOddSipAcrossPartialReads) {
  PacketReceiver rx;
  std::vector<Packet> out;
  for (std::uint8_t b : kOddSip) rx.feed(&b, 1, out);  // one byte per read
  ASSERT_EQ(out.size(), 1u);
  Sip sip;
  ASSERT_TRUE(parseSip(out[0], sip));
  EXPECT_EQ(sip.battery, 130);
  EXPECT_TRUE(sip.motorsEnabled());
  ASSERT_EQ(sip.sonar_count, 1);
  EXPECT_EQ(sip.sonar[0].number, 3);
  EXPECT_EQ(sip.sonar[0].range, 1234);
  EXPECT_TRUE(sip.has_rotvel);
  EXPECT_EQ(sip.battery_x10, 130);
  EXPECT_EQ(sip.digin, 0xFF);
}

TEST(PacketReceiver, EveryFlippedBitFailsTheChecksum) {
  const Bytes good = encodeCommand(cmd::kVel, -200);
  for (std::size_t byte = 3; byte < good.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = good;
      bad[byte] ^= static_cast<std::uint8_t>(1 << bit);
      PacketReceiver rx;
      std::vector<Packet> out;
      rx.feed(bad.data(), bad.size(), out);
      EXPECT_TRUE(out.empty()) << "byte " << byte << " bit " << bit;
    }
  }
  // A flipped data bit is a counted checksum failure, and the next packet still gets through.
  Bytes stream = good;
  stream[5] ^= 0x10;
  const Bytes next = encodeCommand(cmd::kRVel, 15);
  stream.insert(stream.end(), next.begin(), next.end());
  PacketReceiver rx;
  std::vector<Packet> out;
  rx.feed(stream.data(), stream.size(), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].type, cmd::kRVel);
  EXPECT_EQ(rx.stats().checksum_failures, 1u);
}

TEST(PacketReceiver, ResynchronisesAfterGarbage) {
  Bytes stream{'W', 'M', 'S', '2', '\r', 0xFA, 0x00, 0xFB, 0xFA, 0xFA, 0x01};
  const Bytes a = encodeCommand(cmd::kSync0);
  const Bytes b = encodeCommand(cmd::kVel, 200);
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), {0x13, 0x37, 0xFA});
  stream.insert(stream.end(), b.begin(), b.end());
  for (std::size_t chunk : {1u, 3u, 7u, 100u}) {
    PacketReceiver rx;
    std::vector<Packet> out;
    for (std::size_t i = 0; i < stream.size(); i += chunk) {
      rx.feed(&stream[i], std::min(chunk, stream.size() - i), out);
    }
    ASSERT_EQ(out.size(), 2u) << "chunk " << chunk;
    EXPECT_EQ(out[0].type, cmd::kSync0);
    EXPECT_EQ(out[1].type, cmd::kVel);
    EXPECT_EQ(decodeArg(out[1]).value, 200);
  }
}

TEST(PacketReceiver, ACorruptedCountDoesNotSwallowTheFollowingPackets) {
  Bytes first = encodeCommand(cmd::kVel, 100);
  first[2] = 0xF0;  // claims 240 bytes follow
  Bytes stream = first;
  for (int i = 0; i < 3; ++i) {
    const Bytes p = encodeCommand(cmd::kRVel, i);
    stream.insert(stream.end(), p.begin(), p.end());
  }
  PacketReceiver rx;
  std::vector<Packet> out;
  rx.feed(stream.data(), stream.size(), out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(decodeArg(out[2]).value, 2);
}

TEST(PacketReceiver, CountsOneResyncPerLossOfFraming) {
  const Bytes good = encodeCommand(cmd::kVel, 200);
  Bytes bad = good;
  bad[5] ^= 0x10;  // checksum fails
  Bytes stream = good;
  stream.insert(stream.end(), {0x13, 0x37, 0x00, 0x42});  // one episode of junk
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), bad.begin(), bad.end());  // another: a corrupted packet
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), good.begin(), good.end());  // in sync: no resync
  PacketReceiver rx;
  std::vector<Packet> out;
  for (std::uint8_t b : stream) rx.feed(&b, 1, out);  // byte by byte, the worst chunking
  EXPECT_EQ(out.size(), 4u);
  EXPECT_EQ(rx.stats().checksum_failures, 1u);
  EXPECT_EQ(rx.stats().resyncs, 2u);
  EXPECT_EQ(rx.stats().bytes_skipped, 4u + bad.size());
}

TEST(PacketReceiver, AcceptsLongPacketsWithCountAbove128) {
  // Old ARIA read the count as a signed char and lost every packet >= 128 (AriaCoda #15).
  std::vector<std::uint8_t> data(200);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 7);
  const Bytes wire = encodePacket(0x20, data.data(), data.size());
  EXPECT_EQ(wire[2], 203);
  PacketReceiver rx;
  std::vector<Packet> out;
  rx.feed(wire.data(), wire.size(), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].data, data);
  // The largest count, 255.
  std::vector<std::uint8_t> max(kMaxPayload - 1, 0xAB);
  const Bytes big = encodePacket(0x21, max.data(), max.size());
  EXPECT_EQ(big[2], 255);
  rx.feed(big.data(), big.size(), out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].data.size(), max.size());
  std::vector<std::uint8_t> too_big(kMaxPayload, 0);
  EXPECT_THROW(encodePacket(0x21, too_big.data(), too_big.size()), std::length_error);
}

}  // namespace
}  // namespace p3dx::arcos
