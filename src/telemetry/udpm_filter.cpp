#include "p3dx/telemetry/udpm_filter.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <linux/filter.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace p3dx::telemetry {

namespace {

constexpr const char* kDefaultGroup = "239.255.76.67";
constexpr int kDefaultPort = 7667;

int parseInt(const std::string& text, const std::string& what, const std::string& url) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < 0 || v > 65535) {
    throw std::invalid_argument("LCM URL '" + url + "': bad " + what + " '" + text + "'");
  }
  return static_cast<int>(v);
}

// Classic BPF on a UDP socket runs with the packet's data at the UDP header; SKF_NET_OFF
// reaches the IPv4 header, whose destination address is at +16 (RFC 791).
std::vector<sock_filter> program(const UdpmAddress& a) {
  const auto net = static_cast<std::uint32_t>(SKF_NET_OFF);
  return {
      sock_filter{static_cast<std::uint16_t>(BPF_LD | BPF_W | BPF_ABS), 0, 0, net + 16},
      sock_filter{static_cast<std::uint16_t>(BPF_JMP | BPF_JEQ | BPF_K), 0, 1, a.group},
      sock_filter{static_cast<std::uint16_t>(BPF_RET | BPF_K), 0, 0, 0xFFFFFFFFu},  // accept
      sock_filter{static_cast<std::uint16_t>(BPF_RET | BPF_K), 0, 0, 0},            // drop
  };
}

bool boundToPort(int fd, int port) {
  int type = 0;
  socklen_t len = sizeof type;
  if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) return false;
  sockaddr_in addr{};
  len = sizeof addr;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return false;
  return addr.sin_family == AF_INET && ntohs(addr.sin_port) == port;
}

}  // namespace

std::optional<UdpmAddress> parseUdpmUrl(const std::string& url) {
  const std::string scheme = "udpm://";
  if (!url.empty() && url.rfind(scheme, 0) != 0) return std::nullopt;
  std::string rest = url.empty() ? std::string() : url.substr(scheme.size());
  std::string query;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  std::string host = kDefaultGroup;
  UdpmAddress a;
  a.port = kDefaultPort;
  if (!rest.empty()) {
    const auto colon = rest.find(':');
    host = rest.substr(0, colon);
    if (colon != std::string::npos) a.port = parseInt(rest.substr(colon + 1), "port", url);
  }
  in_addr group{};
  if (inet_pton(AF_INET, host.c_str(), &group) != 1) {
    throw std::invalid_argument("LCM URL '" + url + "': bad group address '" + host + "'");
  }
  a.group = ntohl(group.s_addr);
  std::size_t start = 0;
  while (start <= query.size() && !query.empty()) {
    const auto amp = query.find('&', start);
    const std::string item = query.substr(start, amp == std::string::npos ? amp : amp - start);
    if (item.rfind("ttl=", 0) == 0) a.ttl = parseInt(item.substr(4), "ttl", url);
    if (amp == std::string::npos) break;
    start = amp + 1;
  }
  return a;
}

int restrictUdpmReceivers(const UdpmAddress& address) {
  std::vector<sock_filter> code = program(address);
  sock_fprog prog{static_cast<unsigned short>(code.size()), code.data()};
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) throw std::runtime_error("udpm filter: cannot list /proc/self/fd");
  int filtered = 0;
  std::string failure;
  const int dir_fd = dirfd(dir);
  while (const dirent* e = readdir(dir)) {
    char* end = nullptr;
    const long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0' || fd == dir_fd) continue;
    if (!boundToPort(static_cast<int>(fd), address.port)) continue;
    if (setsockopt(static_cast<int>(fd), SOL_SOCKET, SO_ATTACH_FILTER, &prog, sizeof prog) != 0) {
      failure = std::strerror(errno);
      continue;
    }
    ++filtered;
  }
  closedir(dir);
  if (!failure.empty()) throw std::runtime_error("udpm filter: SO_ATTACH_FILTER: " + failure);
  return filtered;
}

int restrictUdpmReceivers(const std::string& url) {
  const std::optional<UdpmAddress> a = parseUdpmUrl(url);
  return a ? restrictUdpmReceivers(*a) : 0;
}

}  // namespace p3dx::telemetry
