#pragma once
/// @file
/// ARCOS client command numbers and server packet types (docs/arcos.md, "Commands", "SIP",
/// "Handshake"; the numbers are those of ARIA's ArCommands.h).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "p3dx/robot/sonar_sequence.hpp"

namespace p3dx::arcos {

/// Client -> robot command numbers.
namespace cmd {
inline constexpr std::uint8_t kPulse = 0;  ///< also SYNC0 (byte-identical)
inline constexpr std::uint8_t kSync0 = 0;
inline constexpr std::uint8_t kOpen = 1;  ///< also SYNC1
inline constexpr std::uint8_t kSync1 = 1;
inline constexpr std::uint8_t kClose = 2;  ///< also SYNC2
inline constexpr std::uint8_t kSync2 = 2;
inline constexpr std::uint8_t kPolling = 3;
inline constexpr std::uint8_t kEnable = 4;
inline constexpr std::uint8_t kSetA = 5;
inline constexpr std::uint8_t kSetV = 6;
inline constexpr std::uint8_t kSetO = 7;
inline constexpr std::uint8_t kMove = 8;
inline constexpr std::uint8_t kRotate = 9;
inline constexpr std::uint8_t kSetRV = 10;
inline constexpr std::uint8_t kVel = 11;
inline constexpr std::uint8_t kHead = 12;
inline constexpr std::uint8_t kDHead = 13;
inline constexpr std::uint8_t kConfig = 18;
inline constexpr std::uint8_t kRVel = 21;
inline constexpr std::uint8_t kSetRA = 23;
inline constexpr std::uint8_t kSonar = 28;
inline constexpr std::uint8_t kStop = 29;
inline constexpr std::uint8_t kVel2 = 32;
inline constexpr std::uint8_t kBumpStall = 44;
inline constexpr std::uint8_t kSonarCycle = 48;
inline constexpr std::uint8_t kHostBaud = 50;
inline constexpr std::uint8_t kEStop = 55;
inline constexpr std::uint8_t kEStopSim = 57;
}  // namespace cmd

/// Robot -> client packet types.
namespace pkt {
inline constexpr std::uint8_t kSync0Echo = 0x00;
inline constexpr std::uint8_t kSync1Echo = 0x01;
inline constexpr std::uint8_t kSync2Reply = 0x02;
inline constexpr std::uint8_t kConfigPac = 0x20;
inline constexpr std::uint8_t kSipStopped = 0x32;
inline constexpr std::uint8_t kSipMoving = 0x33;
/// True for a standard SIP type as p2os accepts them (0x30..0x34).
constexpr bool isSip(std::uint8_t type) {
  return type >= 0x30 && type <= 0x34;
}
}  // namespace pkt

/// The line speeds an ARCOS controller supports, indexed by their HOSTBAUD code (0 = 9600 ..
/// 4 = 115200; docs/arcos.md, "Baud rates"). The one list of them: the driver, the transport and
/// the daemon's configuration check all use it.
inline constexpr std::array<int, 5> kBaudRates{9600, 19200, 38400, 57600, 115200};

/// HOSTBAUD argument for a baud rate; -1 for a rate ARCOS does not support.
constexpr int hostBaudCode(int baud) {
  for (std::size_t i = 0; i < kBaudRates.size(); ++i) {
    if (kBaudRates[i] == baud) return static_cast<int>(i);
  }
  return -1;
}

/// Baud rate for a HOSTBAUD code; 0 for an unknown code.
constexpr int baudForHostCode(int code) {
  return code >= 0 && code < static_cast<int>(kBaudRates.size()) ? kBaudRates[code] : 0;
}

/// The supported rates for messages, joined by `separator` ("9600|19200|...").
inline std::string baudRateList(std::string_view separator) {
  std::string out;
  for (int baud : kBaudRates) {
    if (!out.empty()) out += separator;
    out += std::to_string(baud);
  }
  return out;
}

/// POLLING's argument for a front-array firing sequence (sonars 0..7): one byte per firing,
/// the disc's protocol number 1..8 (docs/arcos.md, "Sonar").
inline std::string pollingArgument(const robot::SonarSequence& sequence) {
  std::string out;
  for (const int n : sequence) out += static_cast<char>(n + 1);
  return out;
}

/// The front array's sequence (sonars 0..7) a POLLING argument sets: its bytes 1..8 in order,
/// at most robot::kMaxSonarSequence of them; the other arrays' discs (9..32) are not the front
/// array's. Empty (an empty argument): the array does not fire.
inline robot::SonarSequence frontSequenceOfPolling(std::string_view argument) {
  robot::SonarSequence out;
  for (const char c : argument) {
    const int disc = static_cast<unsigned char>(c);
    if (disc >= 1 && disc <= 8 && out.size() < robot::kMaxSonarSequence) out.push_back(disc - 1);
  }
  return out;
}

}  // namespace p3dx::arcos
