// Issue 5 end to end: p3dxd's daemon drives the ARCOS emulator over a pseudo-terminal in real
// time along a short route (2 m) and reaches its goal as it does with driver: sim.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "p3dx/arcos/emulator.hpp"
#include "p3dx/arcos/sim_world.hpp"
#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace p3dx::daemon {
namespace {

const std::string kSource = P3DX_SOURCE_DIR;

// A straight route along the corridor map to x = `goal_x`, driven over the serial port `pty`
// in real time; `extra` is more configuration.
DaemonConfig corridorOverPty(const std::string& pty, const std::string& name, double goal_x,
                             const std::string& extra = "") {
  const std::string waypoints = testing::TempDir() + "/" + name + "_waypoints.txt";
  {
    std::ofstream out(waypoints);
    out << "1.5 2.0\n" << goal_x << " 2.0\n";
  }
  const std::string text = "map: " + kSource + "/maps/corridor_test.yaml\n" +
                           "waypoints: " + waypoints + "\n" +
                           "driver: serial\n"
                           "serial: {port: '" +
                           pty +
                           "', baud: 9600}\n"
                           "control: {v_ref: 0.4, no_progress_timeout: 10}\n"
                           "localization: {mode: odometry}\n"
                           "telemetry: {enabled: false}\n" +
                           extra;
  return parseConfig(text, kSource);
}

TEST(DaemonOverEmulator, ShortRouteOverAPtyReachesTheGoal) {
  const geometry::Pose2 start{1.5, 2.0, 0.0};
  arcos::Emulator emulator({}, std::make_unique<arcos::UnicycleWorld>(start));
  const std::string pty = emulator.openPty();
  emulator.start();

  const DaemonConfig config = corridorOverPty(pty, "daemon_emu", 3.5);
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
  // The loop never waits on the serial port: a loop that did would pass its deadlines again
  // and again. A cycle may still be late when the machine is loaded (the process preempted),
  // so the bound is 5 % of the cycles (about 60 at 10 Hz), not none.
  EXPECT_LE(s.loop.overruns, s.loop.cycles / 20) << toHuman(s);
  EXPECT_GT(s.loop.cycles, 30u) << toHuman(s);
}

// The stop zone over the ARCOS link: the emulator's world is the simulator's physics with a box
// across the corridor; the daemon sees it only through the SIP's sonar and must stop short of
// it (no contact, no bumper), wait, and end `blocked` when the way stays shut.
TEST(DaemonOverEmulator, StopsShortOfABoxAcrossTheCorridor) {
  sim::SimParams sp;
  sp.initial_pose = {1.5, 2.0, 0.0};
  sp.odometry = sim::odometryErrorPreset(sim::OdometryErrorKind::kNone);
  sim::BoxObstacle box;
  box.pose = {4.0, 2.0, 0.0};  // its near face at 3.8 m
  box.length = 0.4;
  box.width = 1.8;
  sp.boxes.push_back(box);
  auto world =
      std::make_unique<arcos::SimCoreWorld>(map::loadMap(kSource + "/maps/corridor_test.yaml"), sp);
  const arcos::SimCoreWorld* core = world.get();  // owned by the emulator, read after stop()
  arcos::Emulator emulator({}, std::move(world));
  const std::string pty = emulator.openPty();
  emulator.start();

  const DaemonConfig config =
      corridorOverPty(pty, "daemon_emu_box", 6.0,
                      "avoidance: {stop_distance: 0.25, wait_timeout: 1.5, max_replans: 0}\n");
  const RunSummary s = runDaemon(config, RunOptions{});
  emulator.stop();

  EXPECT_EQ(s.outcome, RunOutcome::kBlocked) << toHuman(s);
  EXPECT_EQ(s.bumps, 0u) << toHuman(s);
  // wait_s counts the cycles held at a standstill; the hold that reaches wait_timeout (1.5 s)
  // lasts through the creeps the stop zone lets through, so less than that, and less again when a
  // loaded machine makes the pty's round trips slower (0.8 s seen under the sanitizers).
  EXPECT_GT(s.wait_s, 0.5) << toHuman(s);
  EXPECT_EQ(core->core().collisions(), 0);
  EXPECT_GT(core->core().minClearance(), 0.1);
  // It drove most of the way: the front (0.19 m ahead of the axle) within 0.6 m of the box.
  EXPECT_GT(core->truePose().x, 3.8 - 0.19 - 0.6);
}

// The receiver's counters were kept but nobody could see them: a link that flips bits and puts
// junk between packets shows its checksum errors and resyncs in P3DX_STATUS and the summary.
TEST(DaemonOverEmulator, TheLinksCountersAreInTheStatusAndTheSummary) {
  const geometry::Pose2 start{1.5, 2.0, 0.0};
  arcos::Emulator emulator({}, std::make_unique<arcos::UnicycleWorld>(start));
  const std::string pty = emulator.openPty();
  emulator.start();
  arcos::FaultConfig faults;
  faults.corrupt_fraction = 0.05;
  faults.garbage_fraction = 0.05;
  emulator.setFaults(faults);

  telemetry::MemoryPublisher published;
  RunOptions options;  // real time
  options.publisher = &published;
  const RunSummary s = runDaemon(corridorOverPty(pty, "daemon_emu_link", 2.5), options);
  emulator.stop();

  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached) << toHuman(s);
  EXPECT_GT(s.link_checksum_errors, 0u) << toHuman(s);
  EXPECT_GT(s.link_resyncs, 0u) << toHuman(s);
  EXPECT_GT(s.link_bytes_skipped, 0u) << toHuman(s);
  EXPECT_NE(toJson(s).find("\"link_checksum_errors\": " + std::to_string(s.link_checksum_errors)),
            std::string::npos);
  EXPECT_NE(toHuman(s).find("checksum errors"), std::string::npos) << toHuman(s);
  const auto statuses = published.decoded<p3dx::status_t>(telemetry::kStatusChannel);
  ASSERT_FALSE(statuses.empty());
  const p3dx::status_t& last = statuses.back();
  EXPECT_GT(last.link_checksum_errors, 0);
  EXPECT_GT(last.link_resyncs, 0);
  EXPECT_LE(last.link_checksum_errors, static_cast<std::int64_t>(s.link_checksum_errors));
}

}  // namespace
}  // namespace p3dx::daemon
