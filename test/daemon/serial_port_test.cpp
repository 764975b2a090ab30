// p3dxd on a serial port, as a careless operator meets it: a second daemon started on the port
// of a running one must be refused at once without disturbing the first (before, it sent SYNC0
// and CLOSE and knocked the first off its link for 2.2 s); SIGTERM while the daemon is still in
// the serial handshake must end it within 1 s (before, 6 s).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/emu_endpoint.hpp"
#include "p3dx/arcos/emulator.hpp"
#include "p3dx/arcos/packet.hpp"
#include "support/subprocess.hpp"

namespace p3dx {
namespace {

const std::string kSource = P3DX_SOURCE_DIR;
const std::string kBinary = std::string(P3DX_BINARY_DIR) + "/apps/p3dxd/p3dxd";

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// A config driving the corridor on `pty`; `tag` names the files.
std::string writeConfig(const std::string& tag, const std::string& pty) {
  const std::string waypoints = testing::TempDir() + "/serial_port_" + tag + ".txt";
  std::ofstream(waypoints) << "1.5 2.0\n9.5 2.0\n";
  const std::string config = testing::TempDir() + "/serial_port_" + tag + ".yaml";
  std::ofstream(config) << "map: " << kSource << "/maps/corridor_test.yaml\n"
                        << "waypoints: " << waypoints << "\n"
                        << "driver: serial\nserial: {port: '" << pty << "', baud: 9600}\n"
                        << "control: {v_ref: 0.4}\nlocalization: {mode: odometry}\n"
                        << "telemetry: {enabled: false}\n";
  return config;
}

/// Starts p3dxd on `config`, its stderr into `err_path`.
pid_t startDaemon(const std::string& config, const std::string& err_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, STDERR_FILENO);
    execl(kBinary.c_str(), kBinary.c_str(), "--config", config.c_str(), "--log-level", "error",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(P3dxdSerialPort, ASecondDaemonOnTheSamePortIsRefusedAtOnce) {
  arcos::Emulator emulator({},
                           std::make_unique<arcos::UnicycleWorld>(geometry::Pose2{1.5, 2.0, 0}));
  const std::string pty = emulator.openPty();
  emulator.start();
  const std::string config = writeConfig("two", pty);
  const pid_t first = startDaemon(config, testing::TempDir() + "/serial_port_first.err");
  const auto t0 = Clock::now();
  while (since(t0) < 10.0 && emulator.status().v < 0.1) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GE(emulator.status().v, 0.1) << "the first daemon never drove";

  const std::string err = testing::TempDir() + "/serial_port_second.err";
  const auto t1 = Clock::now();
  const pid_t second = startDaemon(config, err);
  int status = 0;
  double min_v = 1e9;
  bool exited = false;
  while (!exited && since(t1) < 5.0) {
    min_v = std::min(min_v, emulator.status().v);
    exited = waitpid(second, &status, WNOHANG) == second;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double refused_s = since(t1);
  ASSERT_TRUE(exited) << "the second daemon is still running";
  std::printf("second p3dxd on %s exited after %.0f ms\n", pty.c_str(), refused_s * 1e3);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  EXPECT_NE(slurp(err).find("in use"), std::string::npos) << slurp(err);
  // The first daemon's session never noticed: one handshake, no CLOSE, still driving.
  const arcos::EmulatorStatus st = emulator.status();
  EXPECT_EQ(st.syncs_completed, 1);
  EXPECT_EQ(st.closes, 0);
  EXPECT_EQ(st.state, arcos::EmuState::kOpen);
  EXPECT_GT(min_v, 0.05);

  kill(first, SIGTERM);
  ASSERT_TRUE(test_support::waitExit(first, 5.0, status));
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  emulator.stop();
}

TEST(P3dxdSerialPort, SigtermDuringTheSerialHandshakeEndsItWithinASecond) {
  arcos::EmuEndpoint robot;  // a port whose robot never answers
  const std::string pty = robot.openPty();
  const pid_t pid =
      startDaemon(writeConfig("sigterm", pty), testing::TempDir() + "/serial_port_sigterm.err");
  // Wait until the daemon is in the handshake: its first SYNC0 on the wire.
  const std::vector<std::uint8_t> sync0 = arcos::encodeCommand(arcos::cmd::kSync0);
  std::vector<std::uint8_t> seen;
  const auto t0 = Clock::now();
  while (since(t0) < 10.0 &&
         std::search(seen.begin(), seen.end(), sync0.begin(), sync0.end()) == seen.end()) {
    robot.readAvailable(seen);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_NE(std::search(seen.begin(), seen.end(), sync0.begin(), sync0.end()), seen.end())
      << "the daemon never started the handshake";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // well inside a 1 s SYNC wait
  const auto t1 = Clock::now();
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  const bool exited = test_support::waitExit(pid, 3.0, status);
  const double took_s = since(t1);
  ASSERT_TRUE(exited) << "still in the handshake 3 s after SIGTERM";
  std::printf("SIGTERM during the handshake -> exit after %.0f ms\n", took_s * 1e3);
  EXPECT_LT(took_s, 1.0);
  EXPECT_TRUE(WIFEXITED(status));
}

}  // namespace
}  // namespace p3dx
