// A process that dies with an armed link writes the ARCOS stop bytes to it first: each way a
// daemon can die (an uncaught exception, SIGSEGV, SIGABRT, SIGBUS) in a forked child whose
// "robot link" is one end of a socket pair.
#include "p3dx/arcos/crash_stop.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/packet.hpp"

namespace p3dx::arcos {
namespace {

enum class Death { kUncaughtException, kSegv, kAbort, kBus };

[[noreturn]] void die(Death how) {
  switch (how) {
    case Death::kUncaughtException: {
      // Thrown on another thread, as a failing worker would: std::terminate.
      std::thread t([] { throw std::runtime_error("nobody catches this"); });
      t.join();
      break;
    }
    case Death::kSegv:
      kill(getpid(), SIGSEGV);  // what a bad pointer delivers, without undefined behaviour here
      break;
    case Death::kAbort:
      std::abort();
    case Death::kBus:
      kill(getpid(), SIGBUS);
      break;
  }
  _exit(0);  // not reached: each way above kills the process
}

// Forks a child that arms one end of a socket pair and dies; returns what the other end
// received and the child's wait status.
std::vector<std::uint8_t> bytesFromADyingChild(Death how, int& wait_status) {
  int fds[2];
  EXPECT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    CrashStop armed(fds[1]);
    if (!armed.armed()) _exit(3);
    die(how);
  }
  close(fds[1]);
  std::vector<std::uint8_t> got;
  std::uint8_t buffer[256];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{fds[0], POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n <= 0) break;  // EOF: the child is gone
    got.insert(got.end(), buffer, buffer + n);
  }
  close(fds[0]);
  waitpid(pid, &wait_status, 0);
  return got;
}

std::vector<std::uint8_t> expectedStop() {
  std::vector<std::uint8_t> out;
  for (const auto& packet : {encodeCommand(cmd::kStop), encodeCommand(cmd::kVel, 0),
                             encodeCommand(cmd::kRVel, 0), encodeCommand(cmd::kClose)}) {
    out.insert(out.end(), packet.begin(), packet.end());
  }
  return out;
}

class CrashStopDeath : public testing::TestWithParam<Death> {};

TEST_P(CrashStopDeath, SendsStopVelZeroAndCloseBeforeDying) {
  int status = 0;
  const std::vector<std::uint8_t> got = bytesFromADyingChild(GetParam(), status);
  EXPECT_EQ(got, expectedStop());
  // It still died (a sanitizer's handler may turn the signal into exit 1): never a clean 0.
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 3) << "the link was not armed";
}

INSTANTIATE_TEST_SUITE_P(EveryWayToDie, CrashStopDeath,
                         testing::Values(Death::kUncaughtException, Death::kSegv, Death::kAbort,
                                         Death::kBus));

TEST(CrashStop, StopBytesAreTheFourCommandPackets) {
  std::size_t size = 0;
  const std::uint8_t* bytes = CrashStop::stopBytes(size);
  EXPECT_EQ(std::vector<std::uint8_t>(bytes, bytes + size), expectedStop());
}

TEST(CrashStop, ADisarmedLinkGetsNothing) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  { CrashStop armed(fds[1]); }
  CrashStop::sendToAll();
  pollfd p{fds[0], POLLIN, 0};
  EXPECT_EQ(poll(&p, 1, 50), 0);
  close(fds[0]);
  close(fds[1]);
}

TEST(CrashStop, ANegativeDescriptorIsNotArmed) {
  CrashStop none(-1);
  EXPECT_FALSE(none.armed());
}

}  // namespace
}  // namespace p3dx::arcos
