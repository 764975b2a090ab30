// Issue 5 end to end: p3dxd's daemon drives the ARCOS emulator over a pseudo-terminal in real
// time along a short route (2 m) and reaches its goal as it does with driver: sim.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "p3dx/arcos/emulator.hpp"
#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"

namespace p3dx::daemon {
namespace {

const std::string kSource = P3DX_SOURCE_DIR;

TEST(DaemonOverEmulator, ShortRouteOverAPtyReachesTheGoal) {
  const std::string waypoints = testing::TempDir() + "/daemon_emu_waypoints.txt";
  {
    std::ofstream out(waypoints);
    out << "1.5 2.0\n3.5 2.0\n";
  }
  const geometry::Pose2 start{1.5, 2.0, 0.0};
  arcos::Emulator emulator({}, std::make_unique<arcos::UnicycleWorld>(start));
  const std::string pty = emulator.openPty();
  emulator.start();

  const std::string text = "map: " + kSource + "/maps/corridor_test.yaml\n" +
                           "waypoints: " + waypoints + "\n" +
                           "driver: serial\n"
                           "serial: {port: '" +
                           pty +
                           "', baud: 9600}\n"
                           "control: {v_ref: 0.4, no_progress_timeout: 10}\n"
                           "localization: {mode: odometry}\n"
                           "telemetry: {enabled: false}\n";
  const DaemonConfig config = parseConfig(text, kSource);
  RunOptions options;  // real time
  const RunSummary s = runDaemon(config, options);
  const arcos::EmulatorStatus status = emulator.status();
  emulator.stop();

  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached) << toHuman(s);
  EXPECT_LT(s.final_pose_error_m, 0.15) << toHuman(s);
  // The emulator's true pose: at the goal, the robot stopped, the session closed.
  EXPECT_NEAR(status.true_pose.x, 3.5, 0.15);
  EXPECT_NEAR(status.true_pose.y, 2.0, 0.15);
  EXPECT_NEAR(status.v, 0.0, 1e-6);
  EXPECT_GE(status.closes, 1);
  EXPECT_FALSE(status.motors_enabled);
  EXPECT_EQ(status.watchdog_trips, 0);
  EXPECT_EQ(s.loop.overruns, 0u) << toHuman(s);
}

}  // namespace
}  // namespace p3dx::daemon
