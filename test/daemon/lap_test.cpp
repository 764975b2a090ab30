// End to end in fast simulation: the daemon wired from config/lab.yaml, run in simulated time.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/daemon/run_summary.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"

namespace p3dx::daemon {
namespace {

const std::string kLab = std::string(P3DX_SOURCE_DIR) + "/config/lab.yaml";

RunSummary runLab(std::vector<std::string> overrides,
                  telemetry::MemoryPublisher* publisher = nullptr) {
  overrides.push_back(publisher != nullptr ? "telemetry.enabled=true" : "telemetry.enabled=false");
  const DaemonConfig config = loadConfig(kLab, overrides);
  RunOptions options;
  options.fast = true;
  options.publisher = publisher;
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

// A bench the map does not know, reaching into the north corridor across the planned line: the
// sonar reactions take the robot round it; without them it is hit (the scenario is meaningful).
TEST(Lap, UnmappedBenchInACorridorIsNotHit) {
  const std::vector<std::string> bench = {
      "sim.odometry_error=nominal", "localization.mode=odometry",
      "sim.obstacles=[{at: [25.0, 19.9], length: 1.5, width: 0.5}]"};
  const RunSummary s = runLab(bench);
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_GT(s.min_clearance_m, 0.03) << toHuman(s);
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
  std::vector<std::string> blind = bench;
  blind.push_back("sonar.enabled=false");
  blind.push_back("avoidance.enabled=false");
  EXPECT_GT(runLab(blind).collisions, 0u) << "the bench is not in the way";
}

// A person crossing the south corridor just ahead of the robot: the sonar reactions slow it down
// and it passes behind the person; without them the person is hit.
TEST(Lap, PersonCrossingTheWayIsNotHit) {
  const std::vector<std::string> person = {
      "sim.odometry_error=nominal", "localization.mode=odometry",
      "sim.people=[{from: [16.0, 4.7], to: [16.0, 6.3], speed: 0.5, start_delay: 31, "
      "back_and_forth: false, behavior: blind}]"};
  const RunSummary s = runLab(person);
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
  std::vector<std::string> blind = person;
  blind.push_back("sonar.enabled=false");
  blind.push_back("avoidance.enabled=false");
  EXPECT_GT(runLab(blind).collisions, 0u) << "the person does not cross the robot's way";
}

// A blind person walking the north corridor towards the robot, 0.4 m off its middle
// (config/scenarios/blind_head_on.yaml), on a seed where the robot's step aside came late and the
// walker walked into its tail: the robot goes forward, away from the contact, lets them pass and
// reaches the lab (before, both stood pressed together until the progress watchdog ended the run).
TEST(Lap, ABlindWalkerComingHeadOnIsLetPastAndTheLabReached) {
  const RunSummary s =
      runLab({"sim.seed=2",
              "sim.people=[{from: [7.0, 19.9], to: [34.0, 19.9], speed: 0.6, radius: 0.25, "
              "start_delay: 170, behavior: blind, back_and_forth: false}]"});
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
  EXPECT_LT(s.final_error_m, 0.15) << toHuman(s);
  EXPECT_EQ(s.collisions_moving, 0u) << toHuman(s);
}

// A yielding person walking the middle of the 1.7 m south corridor back and forth
// (config/scenarios/yielding_back_and_forth.yaml): both cannot pass, and the person only stops
// while the robot stands in their line. The robot gives way: it backs off to a pocket off the
// way (the open office door behind it, the lift lobby), waits there until they have passed and
// goes on to the lab; without giving way both stand until the run ends (no progress, blocked).
TEST(Lap, AYieldingPersonInANarrowCorridorIsGivenWayToInAPocket) {
  const std::vector<std::string> person = {
      "sim.people=[{from: [30.0, 5.5], to: [12.0, 5.5], speed: 0.8, radius: 0.25, "
      "start_delay: 20, back_and_forth: true}]"};
  telemetry::MemoryPublisher publisher;
  std::vector<std::string> on = person;
  on.push_back("telemetry.queue_size=100000");
  const RunSummary s = runLab(on, &publisher);
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
  EXPECT_LT(s.final_error_m, 0.15) << toHuman(s);
  EXPECT_EQ(s.collisions_moving, 0u) << toHuman(s);
  // It waited in a pocket, out of the person's line (1.1 m off the corridor's middle): every
  // MODE_GIVING_WAY message is there, and there are some; the way there and on is a detour of
  // its own kind, counted in the summary (and in its detours).
  const auto avoidance = publisher.decoded<p3dx::avoidance_t>(telemetry::kAvoidanceChannel);
  int in_pocket = 0, give_way_detours = 0;
  for (const auto& a : avoidance) {
    const bool south_corridor = a.pose_x > 11.5 && a.pose_x < 31.0 && a.pose_y < 8.5;
    if (a.mode == p3dx::avoidance_t::MODE_GIVING_WAY) {
      EXPECT_TRUE(south_corridor && std::abs(a.pose_y - 5.5) > 1.0) << a.pose_x << ", " << a.pose_y;
      ++in_pocket;
    }
    give_way_detours += a.detour == p3dx::avoidance_t::DETOUR_GIVE_WAY ? 1 : 0;
  }
  EXPECT_GT(in_pocket, 0);
  EXPECT_GT(give_way_detours, 0);
  EXPECT_GT(s.give_ways, 0u) << toHuman(s);
  EXPECT_LE(s.give_ways, s.detours);
  EXPECT_NE(toJson(s).find("\"give_ways\": " + std::to_string(s.give_ways)), std::string::npos);
  std::vector<std::string> off = person;
  off.push_back("avoidance.give_way=false");
  EXPECT_FALSE(runLab(off).goal_reached) << "the robot and the person pass without giving way";
}

// SIMULATION TRUTH on P3DX_SIM_TRUTH, for viewers: the simulator's people where they are (the
// one crossing the corridor stands at its start, then at its end) and its boxes as configured,
// 5 times a second.
TEST(Lap, SimulationTruthHasThePeopleWhereTheyAreAndTheBoxes) {
  telemetry::MemoryPublisher publisher;
  const RunSummary s =
      runLab({"sim.odometry_error=nominal", "localization.mode=odometry",
              "sim.people=[{from: [16.0, 4.7], to: [16.0, 6.3], speed: 0.5, start_delay: 31, "
              "back_and_forth: false, behavior: blind}]",
              "sim.obstacles=[{at: [25.0, 19.9], length: 1.5, width: 0.5, yaw: 0.1}]",
              "telemetry.queue_size=100000"},
             &publisher);
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
  const auto truth = publisher.decoded<p3dx::sim_truth_t>(telemetry::kSimTruthChannel);
  EXPECT_NEAR(static_cast<double>(truth.size()), 5.0 * s.duration_s, 3.0);
  ASSERT_FALSE(truth.empty());
  for (const p3dx::sim_truth_t& t : truth) {
    ASSERT_EQ(t.n_boxes, 1);
    EXPECT_EQ(t.box_x[0], 25.0);
    EXPECT_EQ(t.box_y[0], 19.9);
    EXPECT_EQ(t.box_yaw[0], 0.1);
    EXPECT_EQ(t.box_length[0], 1.5);
    EXPECT_EQ(t.box_width[0], 0.5);
    EXPECT_EQ(t.n_discs, 0);
    ASSERT_EQ(t.n_people, 1);
    EXPECT_EQ(t.person_radius[0], 0.25);
    EXPECT_NEAR(t.person_x[0], 16.0, 1e-9);
  }
  EXPECT_NEAR(truth.front().person_y[0], 4.7, 1e-9);
  EXPECT_NEAR(truth.back().person_y[0], 6.3, 1e-9);
  EXPECT_LT(truth.front().utime, truth.back().utime);
}

// The north corridor closed by a box: the robot stops short of it, waits, replans the rest of
// the mission from where it is (the floor's other way round), publishes the new plan on
// P3DX_PLAN and reaches the lab without touching anything.
TEST(Lap, AClosedNorthCorridorIsReplannedRoundAndThePlanPublished) {
  telemetry::MemoryPublisher publisher;
  const RunSummary s = runLab({"sim.obstacles=[{at: [20, 19.5], length: 0.4, width: 1.9, yaw: 0}]",
                               "telemetry.queue_size=100000"},
                              &publisher);
  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached) << toHuman(s);
  EXPECT_LT(s.final_error_m, 0.15) << toHuman(s);
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_GE(s.replans, 1u) << toHuman(s);
  EXPECT_GT(s.wait_s, 5.0) << toHuman(s);
  EXPECT_GT(s.distance_m, 120.0) << "the way round is longer than the lap";
  // The path check (on by default) weighed the window at the box and kept the belief: the box's
  // readings are left out (localization.mcl.path_unmapped; ClosedNorthCorridor below).
  EXPECT_GT(s.path_checks, 20u) << toHuman(s);
  EXPECT_EQ(s.path_relocalizations, 0u) << toHuman(s);
  EXPECT_LT(s.estimate_max_m, 0.5) << toHuman(s);
  const auto plans = publisher.decoded<p3dx::plan_t>(telemetry::kPlanChannel);
  ASSERT_EQ(plans.size(), 1u + s.replans + s.detours);
  // The new plan starts where the robot was held, east of the box, and never passes it: nothing
  // in the north corridor (y > 18.5) between the box and the west corridor (x = 5.5).
  const p3dx::plan_t& replanned = plans.back();
  EXPECT_GT(replanned.x.front(), 20.3);
  EXPECT_NEAR(replanned.y.front(), 19.5, 0.3);
  for (int i = 0; i < replanned.n; ++i) {
    if (replanned.y[i] > 18.5) {
      ASSERT_FALSE(replanned.x[i] > 7.0 && replanned.x[i] < 20.3) << "sample " << i;
    }
  }
  // P3DX_AVOIDANCE: about 2 Hz; while held the stop zone stops the robot and the layer holds
  // the box's face (x = 20.2), seen from the east; the replan and its wait are counted.
  const auto avoid = publisher.decoded<p3dx::avoidance_t>(telemetry::kAvoidanceChannel);
  EXPECT_GE(avoid.size(), static_cast<std::size_t>(2.0 * s.duration_s) - 1);
  EXPECT_LE(avoid.size(), static_cast<std::size_t>(2.0 * s.duration_s) + 40);
  std::size_t waiting = 0;
  double held_s = 0.0;
  for (const p3dx::avoidance_t& a : avoid) {
    if (a.mode != p3dx::avoidance_t::MODE_WAITING) continue;
    ++waiting;
    held_s = std::max(held_s, a.held_s);
    EXPECT_EQ(a.zone, p3dx::avoidance_t::ZONE_STOP);
    EXPECT_GT(a.pose_x, 20.3);
    EXPECT_GE(a.travel_to_contact, 0.0);
    EXPECT_LE(a.travel_to_contact, a.stop_distance);
    ASSERT_EQ(a.cell_x.size(), static_cast<std::size_t>(a.n_cells));
    int on_box = 0;
    for (int i = 0; i < a.n_cells; ++i) {
      on_box += std::abs(a.cell_x[i] - 20.25) < 0.3 && std::abs(a.cell_y[i] - 19.5) < 0.9;
    }
    EXPECT_GT(on_box, 0);
    EXPECT_GT(a.n_returns, 0);
  }
  EXPECT_GT(waiting, 5u);
  EXPECT_GT(held_s, 5.0);
  EXPECT_EQ(avoid.back().replans, static_cast<std::int32_t>(s.replans));
  EXPECT_NEAR(avoid.back().wait_s, s.wait_s, 0.5);
}

// Why the path check leaves out the readings an unmapped obstacle gives: with them, the box
// closing the north corridor, seen while the robot is held and turns for the way round, fits
// another place of the map better than the true one (the corridor's end there), twice in a
// row, and the check throws a good belief away (docs/localization.md, "Path check").
TEST(Lap, AClosedNorthCorridorRelocalizesTheRobotWronglyWhenTheBoxCounts) {
  const RunSummary s = runLab({"sim.obstacles=[{at: [20, 19.5], length: 0.4, width: 1.9, yaw: 0}]",
                               "localization.mcl.path_unmapped=false"});
  EXPECT_GE(s.path_relocalizations, 1u) << toHuman(s);
  EXPECT_GT(s.estimate_max_m, 2.0) << toHuman(s);
}

// The suite's bench (config/scenarios/bench.yaml): 0.9 m of the 1.8 m north corridor, its
// edge on the robot's line. Held short of it, the robot takes local detours through the
// narrowed way (quadtree cells of the layer's resolution; the stop zone's returns on the walls
// left to the map) and reaches the lab without touching it, its detour on P3DX_AVOIDANCE.
TEST(Lap, ABenchHalfAcrossTheNorthCorridorIsPassedByADetour) {
  telemetry::MemoryPublisher publisher;
  const RunSummary s =
      runLab({"sim.seed=2", "sim.obstacles=[{at: [25.0, 19.95], length: 1.5, width: 0.9, yaw: 0}]",
              "telemetry.queue_size=100000"},
             &publisher);
  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached) << toHuman(s);
  EXPECT_EQ(s.collisions, 0u) << toHuman(s);
  EXPECT_GE(s.detours, 1u) << toHuman(s);
  EXPECT_EQ(s.replans, 0u) << toHuman(s);
  EXPECT_LT(s.wait_s, 5.0) << toHuman(s);
  // The first detour, taken where the robot was held short of the bench (east of its face at
  // x = 25.75), goes round the face south of the bench's edge (y 19.5) by more than the robot's
  // half width; what lies behind the face the sonars see only on the way past it (then the
  // stop zone and the next detour take over).
  bool passed = false;
  for (const auto& a : publisher.decoded<p3dx::avoidance_t>(telemetry::kAvoidanceChannel)) {
    if (a.detour != p3dx::avoidance_t::DETOUR_ROUND || a.n_detour == 0) continue;
    ASSERT_GT(a.detour_x.front(), 25.75) << "the first detour starts at the bench's face";
    for (int i = 0; i < a.n_detour; ++i) {
      passed = passed || (a.detour_x[i] > 25.3 && a.detour_x[i] < 25.75 && a.detour_y[i] < 19.3);
    }
    break;
  }
  EXPECT_TRUE(passed);
}

// Issue 4 in process: the lap publishes the expected channels at the expected rates, and the
// run is the same, cycle for cycle, whether telemetry is on or off.
TEST(Lap, TelemetryChannelsAndRatesAndTheLoopUnchanged) {
  const std::vector<std::string> o = {"sim.odometry_error=nominal", "localization.mode=mcl",
                                      "telemetry.queue_size=100000"};
  telemetry::MemoryPublisher publisher;
  const RunSummary on = runLab(o, &publisher);
  const RunSummary off = runLab(o);
  EXPECT_EQ(on.loop.cycles, off.loop.cycles);
  EXPECT_DOUBLE_EQ(on.final_error_m, off.final_error_m);
  EXPECT_DOUBLE_EQ(on.rms_cross_track_m, off.rms_cross_track_m);
  EXPECT_DOUBLE_EQ(on.estimate_rms_m, off.estimate_rms_m);
  EXPECT_EQ(on.telemetry_dropped, 0u);

  const auto states = publisher.decoded<p3dx::state_t>(telemetry::kStateChannel);
  ASSERT_EQ(states.size(), on.loop.cycles);
  const double span_s = (states.back().utime - states.front().utime) * 1e-6;
  EXPECT_NEAR((states.size() - 1) / span_s, 10.0, 1e-6);  // control.rate_hz
  EXPECT_TRUE(states.back().has_truth);
  EXPECT_TRUE(states.back().has_estimate);
  EXPECT_EQ(publisher.count(telemetry::kSonarChannel), on.loop.cycles);
  const auto plans = publisher.decoded<p3dx::plan_t>(telemetry::kPlanChannel);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_GT(plans[0].n, 100);
  EXPECT_EQ(plans[0].n_waypoints, 14);
  const auto status = publisher.decoded<p3dx::status_t>(telemetry::kStatusChannel);
  EXPECT_GE(status.size(), static_cast<std::size_t>(on.duration_s));      // >= 1 Hz
  EXPECT_LE(status.size(), static_cast<std::size_t>(on.duration_s) + 5);  // ~1 Hz + changes
  EXPECT_EQ(status.back().mode, p3dx::status_t::MODE_DONE);
  // P3DX_AVOIDANCE at 2 Hz on the empty floor: nothing marked, no detour, never held.
  const auto avoid = publisher.decoded<p3dx::avoidance_t>(telemetry::kAvoidanceChannel);
  EXPECT_NEAR(static_cast<double>(avoid.size()), 2.0 * on.duration_s, 3.0);
  for (const p3dx::avoidance_t& a : avoid) {
    EXPECT_EQ(a.detour, p3dx::avoidance_t::DETOUR_NONE);
    EXPECT_EQ(a.replans, 0);
  }
}

}  // namespace
}  // namespace p3dx::daemon
