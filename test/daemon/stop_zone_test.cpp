// The stop zone wired into the loop, end to end in fast simulation on the 1.8 m corridor: the
// robot never drives into a box across its way (avoidance on), stops short of it, and, the way
// staying shut, ends `blocked` naming where; a box beside the way does not stop it; without the
// avoidance step the same box is driven into.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"

namespace p3dx::daemon {
namespace {

const std::string kSource = P3DX_SOURCE_DIR;

RunSummary runCorridor(const std::string& extra,
                       const std::string& control = "{v_ref: 0.5, no_progress_timeout: 20}") {
  const std::string waypoints = testing::TempDir() + "/stop_zone_waypoints.txt";
  {
    std::ofstream out(waypoints);
    out << "1.5 2.0\n12.0 2.0\n";
  }
  const std::string text = "map: " + kSource + "/maps/corridor_test.yaml\n" +
                           "waypoints: " + waypoints + "\n" + "control: " + control + "\n" +
                           "localization: {mode: odometry}\n"
                           "telemetry: {enabled: false}\n" +
                           extra;
  RunOptions options;
  options.fast = true;
  return runDaemon(parseConfig(text, kSource), options);
}

// A box across the whole corridor at x = 7 (its near face at 6.8 m).
const std::string kWall =
    "sim: {odometry_error: none, obstacles: [{at: [7.0, 2.0], length: 0.4, width: 1.8}]}\n";

TEST(StopZone, NeverDrivesIntoABoxAcrossTheWayAndEndsBlockedNamingWhere) {
  const RunSummary s =
      runCorridor(kWall + "avoidance: {stop_distance: 0.25, wait_timeout: 3, max_replans: 0}\n");
  EXPECT_EQ(s.outcome, RunOutcome::kBlocked) << toHuman(s);
  EXPECT_NE(s.fault.find("blocked at ("), std::string::npos) << s.fault;
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_EQ(s.bumps, 0u) << toHuman(s);
  // Stopped with its front (0.19 m ahead of the axle) short of the box; the sonar sees it from
  // its ring, 0.1-0.2 m behind the front, so the gap is about stop_distance.
  EXPECT_GT(s.min_clearance_m, 0.1) << toHuman(s);
  EXPECT_GT(s.wait_s, 2.5) << toHuman(s);
  EXPECT_GT(s.distance_m, 4.5) << "it drove up to the box";
}

TEST(StopZone, NoWayRoundEndsBlockedWithThePlannersReason) {
  const RunSummary s =
      runCorridor(kWall + "avoidance: {wait_timeout: 2, detour_after: 1, max_replans: 2}\n");
  EXPECT_EQ(s.outcome, RunOutcome::kBlocked) << toHuman(s);
  EXPECT_NE(s.fault.find("blocked at ("), std::string::npos) << s.fault;
  EXPECT_NE(s.fault.find("no way from"), std::string::npos) << s.fault;
  EXPECT_EQ(s.replans, 0u);
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
}

// With the sonar blind (every reading dropped) the box is touched: each bump stops the robot,
// backs it off and lets it go on, until the third bump at the same place ends the run.
TEST(StopZone, RepeatedBumpsAtOnePlaceAreAFault) {
  const RunSummary s = runCorridor(
      "sim: {odometry_error: none, sonar: {dropout: 1},\n"
      "      obstacles: [{at: [7.0, 2.0], length: 0.4, width: 1.8}]}\n"
      "avoidance: {max_bumps: 3, bump_radius: 0.5}\n");
  EXPECT_EQ(s.outcome, RunOutcome::kFault) << toHuman(s);
  EXPECT_EQ(s.fault, "repeated bumps at one place");
  EXPECT_EQ(s.bumps, 3u) << toHuman(s);
  EXPECT_EQ(s.collisions, 3u) << toHuman(s);
}

TEST(StopZone, ABoxBesideTheWayDoesNotStopTheRobot) {
  // 0.3 m wide against the left wall: 0.45 m between its edge and the robot's side.
  const RunSummary s = runCorridor(
      "sim: {odometry_error: none, obstacles: [{at: [7.0, 2.65], length: 1.0, width: 0.3}]}\n"
      "avoidance: {wait_timeout: 3}\n");
  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached) << toHuman(s);
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_LT(s.wait_s, 0.5) << toHuman(s);
}

// Someone standing against the corridor's right wall steps across it, blind, at 0.5 or 0.7 m/s,
// as the robot comes by at 0.3 m/s (the lab's speed) with its nose 0.5 m to 0.25 m short of
// their line (start times 13.3-14.0 s): the stop zone sees them coming in only a few tenths of a
// second before the nose gets there, and from 0.3 m/s no braking is in time when the -30 and -50
// degree sonars fired just before they start (their next readings come 0.32 s later). The
// slowdown beside what the layer holds has the robot pass them standing at 0.15 m/s: no start
// is a moving contact. Without it (the hard stop and the hard slowdown alone, docs/safety.md)
// some are (13.7 s at 0.5 m/s; 13.7-13.9 s at 0.7 m/s), and with neither each start at 0.5 m/s.
std::string steppingIn(const std::string& speed, const std::string& start) {
  return std::string("sim: {odometry_error: none, people: [{from: [6.0, 1.35], to: [6.0, 2.65], ") +
         "speed: " + speed + ", radius: 0.25, start_delay: " + start +
         ", behavior: blind, back_and_forth: false}]}\n";
}

TEST(StopZone, SomeoneSteppingInFromBesideThePathIsNotDrivenInto) {
  const std::string lab_speed = "{v_ref: 0.3, no_progress_timeout: 20}";
  const std::vector<std::string> starts = {"13.3", "13.4", "13.5", "13.6",
                                           "13.7", "13.8", "13.9", "14.0"};
  std::uint64_t without_slowdown = 0;
  for (const char* speed : {"0.5", "0.7"}) {
    for (const std::string& start : starts) {
      const std::string sim = steppingIn(speed, start);
      const RunSummary s = runCorridor(sim, lab_speed);
      EXPECT_EQ(s.outcome, RunOutcome::kGoalReached) << speed << " " << start << ": " << toHuman(s);
      EXPECT_EQ(s.collisions_moving, 0u) << speed << " " << start << ": " << toHuman(s);
      if (std::string(speed) == "0.7" || start == "13.7") {
        without_slowdown +=
            runCorridor(sim + "avoidance: {beside_speed: 0}\n", lab_speed).collisions_moving;
      }
      if (std::string(speed) == "0.5") {
        const RunSummary soft =
            runCorridor(sim + "avoidance: {beside_speed: 0, stop_decel: 0}\n", lab_speed);
        EXPECT_GT(soft.collisions_moving, 0u) << start << ": " << toHuman(soft);
      }
    }
  }
  EXPECT_GT(without_slowdown, 0u);
}

TEST(StopZone, WithoutTheAvoidanceStepTheBoxIsDrivenInto) {
  const RunSummary s = runCorridor(kWall + "avoidance: {enabled: false}\n");
  EXPECT_EQ(s.outcome, RunOutcome::kFault) << toHuman(s);
  EXPECT_GT(s.collisions, 0u) << toHuman(s);
}

}  // namespace
}  // namespace p3dx::daemon
