// The collision monitor: stops before a return inside stop_distance of travel, slows by time to
// collision, lets the robot turn in place when the sides are clear, and looks at the footprint,
// not a radius.

#include "p3dx/control/collision_monitor.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace p3dx::control {
namespace {

const CollisionMonitorParams kParams{};

MonitorResult run(const robot::VelocityCommand& cmd, const std::vector<Eigen::Vector2d>& pts,
                  const CollisionMonitorParams& p = kParams) {
  return monitorCommand(cmd, pts.data(), pts.size(), p);
}

TEST(CollisionMonitor, StopsForAReturnInsideTheStopDistanceButStillTurnsInPlace) {
  // A wall 0.2 m ahead of the front edge (0.21 m ahead of the axle).
  const std::vector<Eigen::Vector2d> wall{{0.41, -0.1}, {0.41, 0.0}, {0.41, 0.1}};
  const MonitorResult r = run({0.3, 0.4}, wall);
  EXPECT_EQ(r.state, MonitorState::kStop);
  EXPECT_DOUBLE_EQ(r.command.v, 0.0);
  EXPECT_DOUBLE_EQ(r.command.omega, 0.4);  // turning in place sweeps nothing at 0.2 m
  EXPECT_LT(r.travel_to_contact, 0.2);     // on the arc a corner meets the wall first
  EXPECT_NEAR(run({0.3, 0.0}, wall).travel_to_contact, 0.2, 1e-9);
}

TEST(CollisionMonitor, AReturnBesideThePathDoesNotStopTheRobot) {
  // 0.3 m to the left of the centre line, 0.3 m ahead: outside the swept footprint.
  const std::vector<Eigen::Vector2d> side{{0.5, 0.3}, {1.0, -0.3}};
  const MonitorResult r = run({0.3, 0.0}, side);
  EXPECT_EQ(r.state, MonitorState::kFree);
  EXPECT_DOUBLE_EQ(r.command.v, 0.3);
  // The same point 0.2 m to the side is inside the footprint's path (half width 0.2125 + 0.05).
  const MonitorResult r2 = run({0.3, 0.0}, {{0.35, 0.2}});
  EXPECT_EQ(r2.state, MonitorState::kStop);
}

TEST(CollisionMonitor, SlowsByTimeToCollision) {
  // 0.5 m of travel left: v <= (0.5 - 0.25) / 1.5.
  const MonitorResult r = run({0.3, 0.1}, {{0.71, 0.0}});
  EXPECT_EQ(r.state, MonitorState::kSlow);
  EXPECT_NEAR(r.command.v, 0.25 / 1.5, 0.01);
  EXPECT_NEAR(r.command.omega / r.command.v, 0.1 / 0.3, 1e-9);  // same arc
  // Far away: unchanged.
  EXPECT_EQ(run({0.3, 0.0}, {{2.5, 0.0}}).state, MonitorState::kFree);
}

TEST(CollisionMonitor, ATurnInPlaceThatWouldSweepAReturnIsDropped) {
  // A point just beside the left rear corner: a right turn swings that corner into it, a left
  // turn swings it away.
  const std::vector<Eigen::Vector2d> pts{{-0.28, 0.25}};
  const MonitorResult right = run({0.0, -0.8}, pts);
  EXPECT_TRUE(right.turn_blocked);
  EXPECT_DOUBLE_EQ(right.command.omega, 0.0);
  EXPECT_EQ(right.state, MonitorState::kStop);
  const MonitorResult left = run({0.0, 0.8}, pts);
  EXPECT_FALSE(left.turn_blocked);
  EXPECT_DOUBLE_EQ(left.command.omega, 0.8);
}

TEST(CollisionMonitor, ReverseLooksBehind) {
  const std::vector<Eigen::Vector2d> behind{{-0.45, 0.0}};
  EXPECT_EQ(run({-0.2, 0.0}, behind).state, MonitorState::kStop);
  EXPECT_EQ(run({0.3, 0.0}, behind).state, MonitorState::kFree);
}

TEST(CollisionMonitor, TravelToContactFollowsTheArc) {
  const MonitorFootprint fp;
  // Straight: exact.
  EXPECT_NEAR(travelToContact({1.21, 0.0}, 0.0, 1, fp, 0.0, 3.0), 1.0, 1e-12);
  // On a left arc of radius 1 m, a point on the circle the robot drives along is met; a point
  // straight ahead 1.5 m is not (the robot curves away from it).
  const double quarter = travelToContact({1.0, 1.0}, 1.0, 1, fp, 0.0, 3.0);
  EXPECT_GT(quarter, 1.0);
  EXPECT_LT(quarter, 0.5 * M_PI);
  EXPECT_DOUBLE_EQ(travelToContact({1.5, -0.8}, 1.0, 1, fp, 0.0, 3.0), 3.0);
}

// Whatever the returns and the command, the monitored command never moves the robot towards a
// return closer than stop_distance along its arc.
TEST(CollisionMonitor, NeverDrivesIntoAReturnInsideTheStopDistance) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 2.0), uy(-1.0, 1.0), uv(-0.6, 0.6), uw(-1.2, 1.2);
  int stops = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 6; ++i) pts.emplace_back(ux(rng), uy(rng));
    const robot::VelocityCommand cmd{uv(rng), uw(rng)};
    const MonitorResult r = run(cmd, pts);
    if (std::abs(r.command.v) < 1e-12) {
      ++stops;
      continue;
    }
    const int dir = r.command.v > 0 ? 1 : -1;
    for (const auto& p : pts) {
      const double travel = travelToContact(p, r.command.omega / r.command.v, dir,
                                            kParams.footprint, kParams.side_margin, 3.0);
      ASSERT_GT(travel, kParams.stop_distance) << "trial " << trial << ": v " << r.command.v
                                               << " towards (" << p.x() << ", " << p.y() << ")";
    }
    // And never faster than the command asked.
    ASSERT_LE(std::abs(r.command.v), std::abs(cmd.v) + 1e-12);
  }
  EXPECT_GT(stops, 100);  // the property was exercised
}

}  // namespace
}  // namespace p3dx::control
