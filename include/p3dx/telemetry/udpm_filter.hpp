#pragma once
/// @file
/// Who may talk to a udpm:// subscriber. LCM 1.3.1's udpm provider binds its receive socket
/// to INADDR_ANY:port and joins the group, so any datagram that reaches the port is taken,
/// including a unicast to the port from anywhere on the network (ttl=0 limits only what is
/// sent). This attaches a kernel socket filter (classic BPF, SO_ATTACH_FILTER) to the
/// process's receive sockets on that port that lets through only datagrams addressed to the
/// group. A multicast to the group from another host on the LAN still arrives: what decides
/// whether a command is obeyed is not the network (docs/telemetry.md, "Who can send to the
/// daemon").

#include <cstdint>
#include <optional>
#include <string>

namespace p3dx::telemetry {

/// The parts of a udpm:// URL that decide what is received.
struct UdpmAddress {
  std::uint32_t group = 0;  ///< IPv4 group address, host byte order
  int port = 0;             ///< UDP port
  int ttl = 0;              ///< the URL's ttl (LCM's default when absent: 0)
};

/// Parses "udpm://A.B.C.D:PORT?ttl=N" (LCM's defaults for what is absent: 239.255.76.67,
/// 7667, ttl 0; an empty URL is LCM's default udpm URL). std::nullopt when the URL is not a
/// udpm:// URL (memq://, file://): nothing to filter then. Throws std::invalid_argument for a
/// udpm URL whose address, port or ttl does not parse.
std::optional<UdpmAddress> parseUdpmUrl(const std::string& url);

/// Attaches the filter to every UDP socket of this process bound to @p address.port.
/// Returns how many sockets were filtered (0: LCM has not opened its receive socket yet:
/// call this after subscribing). Throws std::runtime_error when the kernel refuses a filter.
int restrictUdpmReceivers(const UdpmAddress& address);

/// restrictUdpmReceivers() for @p url when it is a udpm URL; 0 for other providers.
int restrictUdpmReceivers(const std::string& url);

}  // namespace p3dx::telemetry
