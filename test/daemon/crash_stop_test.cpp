// A dying daemon still stops the robot: p3dxd drives the ARCOS emulator over a pty in real
// time; mid-run it dies (SIGSEGV, SIGABRT, an uncaught exception) and the emulator must
// receive STOP within 300 ms of the death, with the last velocity command zero. Before, the
// robot kept its last velocity until the firmware watchdog stopped it 2 s later.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "p3dx/arcos/emulator.hpp"

namespace p3dx {
namespace {

const std::string kSource = P3DX_SOURCE_DIR;
const std::string kBinary = std::string(P3DX_BINARY_DIR) + "/apps/p3dxd/p3dxd";

using Clock = std::chrono::steady_clock;

enum class Death { kSegv, kAbort, kUncaughtException };

struct Outcome {
  bool moving = false;           // the robot was driving when the daemon died
  bool stopped = false;          // a STOP arrived after the death
  double stop_after_s = 1e9;     // from the death to the STOP
  int last_vel_mm_s = -1;        // the last VEL command the emulator got
  bool died_abnormally = false;  // the process did not exit cleanly
};

Outcome runAndKill(Death how, const std::string& tag) {
  const std::string waypoints = testing::TempDir() + "/crash_stop_" + tag + ".txt";
  {
    std::ofstream out(waypoints);
    out << "1.5 2.0\n9.5 2.0\n";  // long enough to still be driving at the kill
  }
  arcos::Emulator emulator({},
                           std::make_unique<arcos::UnicycleWorld>(geometry::Pose2{1.5, 2.0, 0}));
  const std::string pty = emulator.openPty();
  emulator.start();
  const std::string config = testing::TempDir() + "/crash_stop_" + tag + ".yaml";
  {
    std::ofstream out(config);
    out << "map: " << kSource << "/maps/corridor_test.yaml\n"
        << "waypoints: " << waypoints << "\n"
        << "driver: serial\nserial: {port: '" << pty << "', baud: 9600}\n"
        << "control: {v_ref: 0.4}\nlocalization: {mode: odometry}\ntelemetry: {enabled: false}\n";
  }
  const pid_t pid = fork();
  if (pid == 0) {
    if (how == Death::kUncaughtException) setenv("P3DX_TEST_DIE_ON_SIGUSR1", "1", 1);
    execl(kBinary.c_str(), kBinary.c_str(), "--config", config.c_str(), "--log-level", "off",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  Outcome o;
  const auto start = Clock::now();
  // Wait until it drives (the handshake takes a few hundred ms).
  while (Clock::now() - start < std::chrono::seconds(10) && emulator.status().v < 0.1) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  o.moving = emulator.status().v >= 0.1;
  const int stops_before = emulator.status().stop_commands;
  const auto death = Clock::now();
  kill(pid, how == Death::kSegv ? SIGSEGV : how == Death::kAbort ? SIGABRT : SIGUSR1);
  while (Clock::now() - death < std::chrono::seconds(3)) {
    if (emulator.status().stop_commands > stops_before) {
      o.stopped = true;
      o.stop_after_s = std::chrono::duration<double>(Clock::now() - death).count();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  o.died_abnormally = !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  o.last_vel_mm_s = emulator.status().last_vel_mm_s;
  emulator.stop();
  return o;
}

class DaemonDeath : public testing::TestWithParam<Death> {};

// AddressSanitizer keeps SIGSEGV for itself in the sanitizer build (its report pre-empts the
// daemon's handler), so that one case is checked in the plain build only.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsanOwnsSegv = true;
#else
constexpr bool kAsanOwnsSegv = false;
#endif

TEST_P(DaemonDeath, TheRobotGetsAStopWithin300Ms) {
  const Death how = GetParam();
  if (how == Death::kSegv && kAsanOwnsSegv) GTEST_SKIP() << "ASan build: SIGSEGV is ASan's";
  const std::string tag = std::to_string(static_cast<int>(how));
  const Outcome o = runAndKill(how, tag);
  ASSERT_TRUE(o.moving) << "the daemon never drove the emulator";
  EXPECT_TRUE(o.died_abnormally);
  ASSERT_TRUE(o.stopped) << "no STOP reached the robot";
  EXPECT_LT(o.stop_after_s, 0.3);
  EXPECT_EQ(o.last_vel_mm_s, 0);
}

INSTANTIATE_TEST_SUITE_P(EveryWayToDie, DaemonDeath,
                         testing::Values(Death::kSegv, Death::kAbort, Death::kUncaughtException));

}  // namespace
}  // namespace p3dx
