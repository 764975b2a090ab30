// The tracker's composition of the control functions: signs, sonar reactions, the stop and turn
// on a corner, the ramp into the goal, and the end of the run.
#include "p3dx/control/tracker.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace p3dx::control {
namespace {

// Straight along +x from (0, 0) for `length` m, 3 cm apart, then (optionally) a turn on the spot
// of +90 degrees and a straight along +y.
trajectory::Trajectory corner(double length, bool with_turn) {
  trajectory::Trajectory t;
  double s = 0.0;
  for (int i = 0; i * 0.03 <= length + 1e-9; ++i) {
    t.push_back({0.1 * i, 0.03 * i, 0.0, 0.0, 0.3, 0.0, 0.0, s});
    s += 0.03;
  }
  s -= 0.03;
  if (!with_turn) return t;
  const double x = t.back().x;
  for (int k = 1; k <= 20; ++k) {
    t.push_back({t.back().t + 0.1, x, 0.0, k * (geometry::kPi / 2) / 20, 0.0, 0.785, 0.0, s});
  }
  for (int i = 1; i <= 50; ++i) {
    s += 0.03;
    t.push_back({t.back().t + 0.1, x, 0.03 * i, geometry::kPi / 2, 0.3, 0.0, 0.0, s});
  }
  return t;
}

robot::RobotState clearSonar() {
  robot::RobotState rs;
  for (auto& s : rs.sonar) s = {robot::kSonarMaxRange, 0.0};
  return rs;
}

TEST(Tracker, ARobotLeftOfThePathTurnsRight) {
  const auto ref = corner(3.0, false);
  TrackerParams c;
  SonarReactionParams so;
  Tracker tracker(ref, {3.0, 0.0}, c, so, 0.1);
  tracker.setLastCommand({0.3, 0.0});
  const TrackOutput out = tracker.step({0.5, 0.2, 0.0}, clearSonar(), 0.0);  // 0.2 m left
  EXPECT_EQ(out.phase, TrackPhase::kTracking);
  EXPECT_LT(out.e_y, 0.0);
  EXPECT_LT(out.command.omega, 0.0);
  EXPECT_GT(out.command.v, 0.0);
  Tracker right(ref, {3.0, 0.0}, c, so, 0.1);
  right.setLastCommand({0.3, 0.0});
  EXPECT_GT(right.step({0.5, -0.2, 0.0}, clearSonar(), 0.0).command.omega, 0.0);
}

TEST(Tracker, SonarLevelsSlowDownAndTurnAway) {
  const auto ref = corner(3.0, false);
  TrackerParams c;
  c.limits.accel_max = 100.0;  // see the reaction itself, not the acceleration limit
  c.limits.alpha_max = 100.0;
  SonarReactionParams so;
  robot::RobotState rs = clearSonar();
  Tracker free_run(ref, {3.0, 0.0}, c, so, 0.1);
  const double v_free = free_run.step({0.5, 0.0, 0.0}, rs, 0.0).command.v;

  rs.sonar[2] = {0.40, 0.0};  // +30 deg (left), level 1 only
  Tracker level1(ref, {3.0, 0.0}, c, so, 0.1);
  const TrackOutput o1 = level1.step({0.5, 0.0, 0.0}, rs, 0.0);
  EXPECT_EQ(o1.danger_level, 1);
  EXPECT_NEAR(o1.command.v, 0.5 * v_free, 1e-9);

  rs.sonar[2] = {0.30, 0.0};  // level 2 on the left: a quarter of the speed, turn right
  Tracker level2(ref, {3.0, 0.0}, c, so, 0.1);
  const TrackOutput o2 = level2.step({0.5, 0.0, 0.0}, rs, 0.0);
  EXPECT_EQ(o2.danger_level, 2);
  EXPECT_NEAR(o2.command.v, 0.25 * v_free, 1e-9);
  EXPECT_LT(o2.sonar_adjust, 0.0);
  EXPECT_LT(o2.command.omega, 0.0);

  rs.sonar[2] = {0.30, -10.0};  // the same reading, but stale: ignored
  Tracker stale(ref, {3.0, 0.0}, c, so, 0.1);
  EXPECT_EQ(stale.step({0.5, 0.0, 0.0}, rs, 0.0).danger_level, 0);
}

TEST(Tracker, StopsOnACornerTurnsOnTheSpotThenTracksOn) {
  const auto ref = corner(1.0, true);
  TrackerParams c;
  SonarReactionParams so;
  Tracker tracker(ref, {1.0, 1.5}, c, so, 0.1);
  // Drive the ideal unicycle with the tracker's commands.
  geometry::Pose2 pose{0.0, 0.0, 0.0};
  bool pivoted = false;
  double max_v_while_pivoting = 0.0;
  TrackOutput out;
  for (int k = 0; k < 400 && out.phase != TrackPhase::kDone; ++k) {
    out = tracker.step(pose, clearSonar(), 0.1 * k);
    if (out.phase == TrackPhase::kPivoting) {
      pivoted = true;
      max_v_while_pivoting = std::max(max_v_while_pivoting, std::fabs(out.command.v));
    }
    pose.theta += out.command.omega * 0.1;
    pose.x += out.command.v * 0.1 * std::cos(pose.theta);
    pose.y += out.command.v * 0.1 * std::sin(pose.theta);
    EXPECT_LT(std::fabs(pose.x - 1.0) * (pose.y > 0.05 ? 1.0 : 0.0), 0.06) << "off the 2nd leg";
  }
  EXPECT_TRUE(pivoted);
  EXPECT_LT(max_v_while_pivoting, 0.1);  // the slow approach speed, braking to 0
  EXPECT_EQ(out.phase, TrackPhase::kDone);
  EXPECT_LT(std::hypot(pose.x - 1.0, pose.y - 1.5), c.goal_tolerance);
}

// A turn on the spot whose samples go the long way round (a replan keeping the tail off a wall,
// avoidance::prependTurn): the robot turns the way they go, not the shorter way.
TEST(Tracker, ATurnOnTheSpotGoesTheWayItsSamplesGo) {
  // From heading 0 to -90 degrees counter-clockwise (270 degrees), then along -y.
  trajectory::Trajectory ref;
  double t = 0.0;
  const int n = 40;
  for (int k = 0; k <= n; ++k) {
    const double a = geometry::wrapAngle(1.5 * geometry::kPi * k / n);
    ref.push_back({t, 0.0, 0.0, a, 0.0, 1.2, 0.0, 0.0});
    t += 0.1;
  }
  for (int i = 1; i <= 50; ++i) {
    ref.push_back({t, 0.0, -0.03 * i, -geometry::kPi / 2, 0.3, 0.0, 0.0, 0.03 * i});
    t += 0.1;
  }
  TrackerParams c;
  SonarReactionParams so;
  Tracker tracker(ref, {0.0, -1.5}, c, so, 0.1);
  geometry::Pose2 pose{0.0, 0.0, 0.0};
  double turned = 0.0;
  double min_omega = 0.0;
  TrackOutput out;
  for (int k = 0; k < 600 && out.phase != TrackPhase::kDone; ++k) {
    out = tracker.step(pose, clearSonar(), 0.1 * k);
    if (out.phase == TrackPhase::kPivoting) min_omega = std::min(min_omega, out.command.omega);
    turned += out.command.omega * 0.1;
    pose.theta = geometry::wrapAngle(pose.theta + out.command.omega * 0.1);
    pose.x += out.command.v * 0.1 * std::cos(pose.theta);
    pose.y += out.command.v * 0.1 * std::sin(pose.theta);
  }
  EXPECT_GT(min_omega, -1e-6) << "never clockwise while turning";
  EXPECT_NEAR(turned, 1.5 * geometry::kPi, 0.15);
  EXPECT_EQ(out.phase, TrackPhase::kDone);
  EXPECT_LT(std::hypot(pose.x, pose.y + 1.5), c.goal_tolerance);
}

// A turn back on the spot whose way out runs back beside its way in (a give-way's pocket,
// docs/safety.md): arriving 2 cm off the way in, on the way out's side, the search's window
// reaches the way out beyond the whole turn. The turn is made, not jumped (before, the robot
// tracked on facing the way in, the law turning it slowly on the spot for ever).
TEST(Tracker, ATurnBackIsNotJumpedWhereTheWayOutRunsBesideTheWayIn) {
  trajectory::Trajectory ref;
  double t = 0.0;
  for (int i = 0; i <= 40; ++i) {  // in along +x to (1.2, 0)
    ref.push_back({t, 0.03 * i, 0.0, 0.0, 0.3, 0.0, 0.0, 0.03 * i});
    t += 0.1;
  }
  const double out_theta = geometry::kPi - 0.05;
  const int n = 35;
  for (int k = 1; k <= n; ++k) {  // the turn back, counter-clockwise
    ref.push_back({t, 1.2, 0.0, out_theta * k / n, 0.0, 0.8, 0.0, 1.2});
    t += 0.1;
  }
  for (int i = 1; i <= 40; ++i) {  // out, 2 cm beside the way in
    const double d = 0.03 * i;
    ref.push_back({t, 1.2 + d * std::cos(out_theta), 0.02, out_theta, 0.3, 0.0, 0.0, 1.2 + d});
    t += 0.1;
  }
  TrackerParams c;
  SonarReactionParams so;
  Tracker tracker(ref, {ref.back().x, ref.back().y}, c, so, 0.1);
  TrackOutput out;
  bool pivoted = false;
  geometry::Pose2 pose{0.0, 0.02, 0.0};
  for (int k = 0; k <= 40 && !pivoted; ++k) {  // along the way in, 2 cm off it
    pose.x = 0.03 * k;
    out = tracker.step(pose, clearSonar(), 0.1 * k);
    pivoted = out.phase == TrackPhase::kPivoting;
  }
  ASSERT_TRUE(pivoted) << "the turn back was jumped";
  for (int k = 0; k < 100 && out.phase == TrackPhase::kPivoting; ++k) {
    pose.theta = geometry::wrapAngle(pose.theta + out.command.omega * 0.1);
    out = tracker.step(pose, clearSonar(), 5.0 + 0.1 * k);
  }
  EXPECT_NEAR(geometry::wrapAngle(pose.theta - out_theta), 0.0, 0.1);
}

TEST(Tracker, RefusesAShortReference) {
  TrackerParams c;
  SonarReactionParams so;
  trajectory::Trajectory one(1);
  EXPECT_THROW(Tracker(one, {0.0, 0.0}, c, so, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::control
