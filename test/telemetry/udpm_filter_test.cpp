// Unicast to the LCM port must not be a way in. LCM's udpm receive socket is bound to
// INADDR_ANY:7667, so a datagram sent straight to 127.0.0.1:7667 (or from another host) is
// delivered as if it came from the group. The filter lets only datagrams sent to the group
// through. The network part runs inside a private network namespace (the test re-runs itself
// under `unshare -n`), so nothing leaves this machine.
#include "p3dx/telemetry/udpm_filter.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "p3dx/telemetry/lcm_subscriber.hpp"

namespace p3dx::telemetry {
namespace {

const char* const kUrl = "udpm://239.255.76.67:7667?ttl=0";

TEST(UdpmUrl, ParsesGroupPortAndTtl) {
  const auto a = parseUdpmUrl("udpm://239.1.2.3:7700?ttl=1");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->group, 0xEF010203u);
  EXPECT_EQ(a->port, 7700);
  EXPECT_EQ(a->ttl, 1);
  const auto d = parseUdpmUrl("");
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->group, 0xEFFF4C43u);  // LCM's default 239.255.76.67
  EXPECT_EQ(d->port, 7667);
  EXPECT_EQ(d->ttl, 0);
  EXPECT_FALSE(parseUdpmUrl("memq://").has_value());
  EXPECT_THROW(parseUdpmUrl("udpm://239.1.2:7667"), std::invalid_argument);
  EXPECT_THROW(parseUdpmUrl("udpm://239.1.2.3:port"), std::invalid_argument);
  EXPECT_THROW(parseUdpmUrl("udpm://239.1.2.3:7667?ttl=x"), std::invalid_argument);
}

// One LCM "small message" datagram (LCM's UDP framing: magic "LC02", sequence number,
// NUL-terminated channel, payload).
std::vector<std::uint8_t> lcmDatagram(const std::string& channel, std::uint8_t payload) {
  std::string text = std::string("LC02") + std::string("\0\0\0\1", 4) + channel;
  std::vector<std::uint8_t> d(text.begin(), text.end());
  d.push_back(0);
  d.push_back(payload);
  return d;
}

void sendTo(const char* address, const std::vector<std::uint8_t>& datagram) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  const unsigned char ttl = 0;
  setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(7667);
  inet_pton(AF_INET, address, &to.sin_addr);
  ASSERT_EQ(
      sendto(fd, datagram.data(), datagram.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
      static_cast<ssize_t>(datagram.size()));
  close(fd);
}

// The payload bytes received on "CH" after sending a unicast (payload 1) then a multicast
// (payload 2) datagram, with or without the filter.
std::vector<int> receivedPayloads(bool filtered) {
  lcm::LCM lcm(kUrl);
  EXPECT_TRUE(lcm.good());
  std::vector<int> got;
  LcmSubscription sub(lcm, "CH",
                      [&got](const std::string&, const void* data, std::size_t size, std::int64_t) {
                        if (size == 1) got.push_back(*static_cast<const std::uint8_t*>(data));
                      });
  if (filtered) {  // right after subscribing: LCM opens its receive socket in subscribe()
    EXPECT_GE(restrictUdpmReceivers(kUrl), 1);
  }
  sendTo("127.0.0.1", lcmDatagram("CH", 1));
  sendTo("239.255.76.67", lcmDatagram("CH", 2));
  for (int i = 0; i < 10; ++i) lcm.handleTimeout(50);
  return got;
}

// The body that runs inside the namespace.
TEST(UdpmFilterInNetns, UnicastIsDroppedAndTheGroupStillHeard) {
  if (std::getenv("P3DX_IN_NETNS") == nullptr) GTEST_SKIP() << "runs only inside the namespace";
  // Without the filter the unicast gets in: what the filter is for.
  EXPECT_EQ(receivedPayloads(false), (std::vector<int>{1, 2}));
  EXPECT_EQ(receivedPayloads(true), (std::vector<int>{2}));
}

TEST(UdpmFilter, InAPrivateNetworkNamespace) {
  if (std::getenv("P3DX_IN_NETNS") != nullptr) GTEST_SKIP() << "the outer half";
  if (std::system("unshare -n true 2>/dev/null") != 0) {
    GTEST_SKIP() << "unshare -n is not permitted here; this test never sends outside one";
  }
  char self[4096] = {};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof self - 1), 0);
  const std::string cmd =
      "unshare -n sh -c 'set -e; ip link set lo up; ip link set lo multicast on; "
      "ip route add 224.0.0.0/4 dev lo; P3DX_IN_NETNS=1 \"" +
      std::string(self) + "\" --gtest_filter=UdpmFilterInNetns.*' > " + testing::TempDir() +
      "/udpm_filter.out 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(testing::TempDir() + "/udpm_filter.out");
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("[  PASSED  ] 1 test"), std::string::npos) << out;
}

}  // namespace
}  // namespace p3dx::telemetry
