#pragma once
/// @file
/// ARCOS client command numbers and server packet types (reference §3, §4; ARIA ArCommands.h).

#include <cstdint>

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

/// HOSTBAUD argument for a baud rate (0=9600 .. 4=115200); -1 for an unsupported rate.
constexpr int hostBaudCode(int baud) {
  switch (baud) {
    case 9600:
      return 0;
    case 19200:
      return 1;
    case 38400:
      return 2;
    case 57600:
      return 3;
    case 115200:
      return 4;
    default:
      return -1;
  }
}

/// Baud rate for a HOSTBAUD code; 0 for an unknown code.
constexpr int baudForHostCode(int code) {
  switch (code) {
    case 0:
      return 9600;
    case 1:
      return 19200;
    case 2:
      return 38400;
    case 3:
      return 57600;
    case 4:
      return 115200;
    default:
      return 0;
  }
}

}  // namespace p3dx::arcos
