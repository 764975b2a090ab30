// libFuzzer target: the SIP, SYNC2 and CONFIGpac parsers on arbitrary packet bodies (first
// byte = packet type). Properties: no crash / UB / out-of-bounds read; a parsed SIP re-encodes
// and parses back to the same fields; odometry stays finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "p3dx/arcos/sip.hpp"

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace p3dx::arcos;
  if (size == 0) return 0;
  Packet p;
  p.type = data[0];
  p.data.assign(data + 1, data + size);
  Sip sip;
  if (parseSip(p, sip)) {
    Sip back;
    check(parseSip(makeSip(sip), back));
    check(back.xpos == sip.xpos && back.ypos == sip.ypos && back.thpos == sip.thpos &&
          back.flags == sip.flags && back.sonar_count == sip.sonar_count &&
          back.stall_bumpers == sip.stall_bumpers);
    for (std::size_t i = 0; i < sip.sonar_count; ++i) {
      check(back.sonar[i].number == sip.sonar[i].number &&
            back.sonar[i].range == sip.sonar[i].range);
    }
    for (const char* subclass : {"p3dx-sh", "p3dx"}) {
      SipOdometry odo;
      odo.update(sip, *factorsForSubclass(subclass));
      const auto pose = odo.update(back, *factorsForSubclass(subclass));
      check(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta));
      check(std::abs(pose.x) < 1e-9 && std::abs(pose.y) < 1e-9);  // same SIP twice: no motion
    }
  }
  RobotIdentity id;
  if (parseSync2(p, id)) factorsForSubclass(id.subclass);
  ConfigPac config;
  if (parseConfigPac(p, config)) {
    ConfigPac back;
    if (makeConfigPac(config).data.size() <= 252)
      check(parseConfigPac(makeConfigPac(config), back));
  }
  return 0;
}
