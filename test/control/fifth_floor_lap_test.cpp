// The control maths on the real mission: the fifth-floor lap planned by the mission library
// (quadtree + pchip, defaults), tracked at 10 Hz by the default law on an exact unicycle with
// seeded actuation noise, then regulated into the goal. The robot never comes closer to a wall
// than its radius, stays near the path, and ends on the goal.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "p3dx/control/limits.hpp"
#include "p3dx/control/nearest_point.hpp"
#include "p3dx/control/posture_regulation.hpp"
#include "p3dx/control/tracking_law.hpp"
#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/mission.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "test_helpers.hpp"

namespace p3dx::control {
namespace {

TEST(FifthFloorLap, DefaultLawTracksThePlannedLapIntoTheLab) {
  const std::string maps = std::string(P3DX_SOURCE_DIR) + "/maps/";
  const map::ConfigSpace cs(map::loadMap(maps + "fifth_floor.yaml"), map::ConfigSpaceParams{});
  const auto waypoints = mission::readWaypoints(maps + "fifth_floor_mission.txt");
  const mission::MissionResult plan =
      mission::planMission(cs, waypoints, mission::MissionOptions{});
  ASSERT_TRUE(plan.ok) << plan.error;
  const trajectory::Trajectory& ref = plan.trajectory;
  ASSERT_GT(ref.size(), 1000u);

  const TrackingLawParams law;
  const NearestPointParams search;
  const VelocityLimits limits;
  const PostureParams posture;
  const double dt = 0.1, v_cruise = 0.3, v_floor = 0.05;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.03);

  geometry::Pose2 pose{ref.front().x, ref.front().y, ref[1].theta};
  NearestPointState state;
  Twist last;
  double max_cross_track = 0.0;
  double min_clearance = 1e9;
  bool regulating = false;
  int steps = 0;
  for (; steps < 6000; ++steps) {  // 600 s budget for a ~330 s lap
    const NearestPointResult near = nearestPoint(state, ref, pose, search);
    state = near.state;
    Twist desired;
    if (regulating || state.index + 1 >= ref.size()) {
      regulating = true;
      const PostureOutput out = postureRegulation(
          {waypoints.back().x(), waypoints.back().y(), ref.back().theta}, pose, posture);
      if (out.error.rho < 0.03) break;
      desired = out.command;
    } else {
      const TrackingOutput out =
          trackingLaw(boundedSpeedReference(ref[state.index], v_cruise, v_floor), pose, law);
      max_cross_track = std::max(max_cross_track, near.distance);
      desired = out.command;
    }
    last = applyLimits(desired, last, dt, limits);
    const Twist actual{last.v * (1.0 + noise(rng)), last.omega + noise(rng)};
    for (int j = 0; j < 10; ++j) pose = test::integrate(pose, actual, dt / 10);
    min_clearance = std::min(min_clearance, cs.clearanceAt({pose.x, pose.y}));
  }
  EXPECT_TRUE(regulating);
  EXPECT_LT(steps, 6000) << "did not reach the goal";
  EXPECT_LT(std::hypot(pose.x - waypoints.back().x(), pose.y - waypoints.back().y()), 0.05);
  EXPECT_LT(max_cross_track, 0.2);
  EXPECT_GT(min_clearance, 0.25);  // the robot's radius: no contact with anything mapped
  RecordProperty("max_cross_track_m", std::to_string(max_cross_track));
  RecordProperty("min_clearance_m", std::to_string(min_clearance));
}

}  // namespace
}  // namespace p3dx::control
