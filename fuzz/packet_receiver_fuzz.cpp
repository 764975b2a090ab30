// libFuzzer target: the streaming packet receiver, fed in fuzzer-chosen chunks, and every
// parser on what it delivers. Properties: no crash / UB / out-of-bounds read; every delivered
// packet re-encodes to a frame with a valid checksum and decodes back identically; the buffer
// stays bounded.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "p3dx/arcos/packet.hpp"
#include "p3dx/arcos/sip.hpp"

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace p3dx::arcos;
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  ++data;
  --size;
  PacketReceiver rx;
  std::vector<Packet> out;
  SipOdometry odometry;
  const ConversionFactors factors = *factorsForSubclass("p3dx-sh");
  for (std::size_t i = 0; i < size; i += chunk) {
    rx.feed(data + i, std::min(chunk, size - i), out);
    check(rx.pending() <= 2 * 258 + 64);
  }
  for (const Packet& p : out) {
    check(p.data.size() + 3 <= kMaxCount);
    const std::vector<std::uint8_t> wire = encodePacket(p);
    check(checksum(wire.data() + 3, wire.size() - 5) ==
          ((wire[wire.size() - 2] << 8) | wire[wire.size() - 1]));
    PacketReceiver again;
    std::vector<Packet> back;
    again.feed(wire.data(), wire.size(), back);
    check(back.size() == 1 && back[0].type == p.type && back[0].data == p.data);
    Sip sip;
    if (parseSip(p, sip)) odometry.update(sip, factors);
    RobotIdentity id;
    parseSync2(p, id);
    ConfigPac config;
    parseConfigPac(p, config);
    decodeArg(p);
  }
  check(rx.stats().packets == out.size());
  return 0;
}
