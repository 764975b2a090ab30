// End to end in fast simulation: the daemon wired from config/lab.yaml, run in simulated time.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"

namespace p3dx::daemon {
namespace {

const std::string kLab = std::string(P3DX_SOURCE_DIR) + "/config/lab.yaml";

RunSummary runLab(std::vector<std::string> overrides) {
  overrides.push_back("telemetry.enabled=false");
  const DaemonConfig config = loadConfig(kLab, overrides);
  RunOptions options;
  options.fast = true;
  return runDaemon(config, options);
}

// The issue-3 lap: dead reckoning with the nominal (small, random) odometry error.
TEST(Lap, FifthFloorWithNominalOdometryEndsInTheLab) {
  const RunSummary s = runLab({"sim.odometry_error=nominal", "localization.mode=odometry"});
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
  EXPECT_LT(s.final_error_m, 0.15) << toHuman(s);
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_GT(s.min_clearance_m, 0.05);
  EXPECT_GT(s.distance_m, 80.0);  // the whole lap was driven, not a short cut
  EXPECT_LT(s.max_cross_track_m, 0.5);
  EXPECT_EQ(s.loop.overruns, 0u);
  EXPECT_EQ(s.loop.cycles, static_cast<std::uint64_t>(s.duration_s * 10.0 + 1.5));
}

// A bench the map does not know, half across the north corridor on the planned line: the sonar
// reactions take the robot round it.
TEST(Lap, UnmappedBenchInACorridorIsNotHit) {
  const RunSummary s =
      runLab({"sim.odometry_error=nominal", "localization.mode=odometry",
              "sim.obstacles=[{at: [25.0, 19.9], length: 1.5, width: 0.5}]"});
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_GT(s.sonar_level1_cycles, 0u) << "the bench was never seen";
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
}

// A person crossing the south corridor just as the robot comes by.
TEST(Lap, PersonCrossingTheWayIsNotHit) {
  const RunSummary s = runLab(
      {"sim.odometry_error=nominal", "localization.mode=odometry",
       "sim.people=[{from: [16.0, 4.7], to: [16.0, 6.3], speed: 0.6, start_delay: 30}]"});
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_GT(s.sonar_level1_cycles, 0u) << "the person was never seen";
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
}

}  // namespace
}  // namespace p3dx::daemon
