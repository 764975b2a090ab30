#include "p3dx/daemon/relocalization.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace p3dx::daemon {
namespace {

using localization::Confidence;
using localization::Health;

RelocalizeOptions on() {
  RelocalizeOptions o;
  o.enabled = true;
  return o;
}

Health health(Confidence c, std::uint64_t sweeps = 0) {
  Health h;
  h.confidence = c;
  h.sweeps = sweeps;
  return h;
}

// A robot standing in a corridor 0.8 m wide on each side, nothing ahead.
robot::RobotState standing(double now_s) {
  robot::RobotState s;
  s.stamp_s = now_s;
  for (auto& r : s.sonar) r = {robot::kSonarMaxRange, now_s};
  s.sonar.front() = {0.8, now_s};
  s.sonar.back() = {0.8, now_s};
  return s;
}

TEST(Relocalization, OffOrLocalizedLeavesTheRobotToTheMission) {
  Relocalization off{RelocalizeOptions{}};
  Relocalization r{on()};
  for (int k = 0; k < 100; ++k) {
    const double t = 0.1 * k;
    EXPECT_FALSE(off.step(health(Confidence::kLost), standing(t), t).active);
    EXPECT_FALSE(r.step(health(Confidence::kLocalized), standing(t), t).active);
  }
  EXPECT_EQ(r.sweeps(), 0u);
}

TEST(Relocalization, LostStopsTurnsAndGoesOnWhenTheSweepAnswers) {
  const RelocalizeOptions o = on();
  Relocalization r{o};
  double t = 0.0;
  // Lost for less than lost_after_s: still driving.
  EXPECT_FALSE(r.step(health(Confidence::kLost), standing(t), t).active);
  t += 0.5 * o.lost_after_s;
  EXPECT_FALSE(r.step(health(Confidence::kLost), standing(t), t).active);
  // Moving: stopped first, no sweep yet.
  t = o.lost_after_s + 0.1;
  robot::RobotState moving = standing(t);
  moving.v = 0.3;
  RelocalizeOutput out = r.step(health(Confidence::kLost), moving, t);
  EXPECT_TRUE(out.active);
  EXPECT_EQ(out.phase, RelocalizePhase::kStopping);
  EXPECT_DOUBLE_EQ(out.command.v, 0.0);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
  EXPECT_FALSE(out.request_sweep);
  // Standing: the sweep asked for once, then turning on the spot.
  t += 0.1;
  out = r.step(health(Confidence::kLost), standing(t), t);
  EXPECT_TRUE(out.request_sweep);
  EXPECT_EQ(out.phase, RelocalizePhase::kTurning);
  for (int k = 0; k < 50; ++k) {
    t += 0.1;
    Health h = health(Confidence::kLost);
    h.sweeping = true;
    out = r.step(h, standing(t), t);
    EXPECT_FALSE(out.request_sweep);
    EXPECT_DOUBLE_EQ(out.command.v, 0.0);
    EXPECT_DOUBLE_EQ(std::abs(out.command.omega), o.turn_rate);
  }
  // The filter answered: the mission goes on from the new estimate.
  t += 0.1;
  out = r.step(health(Confidence::kLocalized, 1), standing(t), t);
  EXPECT_FALSE(out.active);
  EXPECT_TRUE(out.rejoin);
  EXPECT_EQ(r.sweeps(), 1u);
  t += 0.1;
  EXPECT_FALSE(r.step(health(Confidence::kLocalized, 1), standing(t), t).rejoin);
}

TEST(Relocalization, UncertainForLongStartsASweep) {
  const RelocalizeOptions o = on();
  Relocalization r{o};
  double t = 0.0;
  for (; t < o.uncertain_after_s - 0.05; t += 0.1) {
    EXPECT_FALSE(r.step(health(Confidence::kUncertain), standing(t), t).active) << t;
  }
  // A localized cycle in between starts the count again.
  EXPECT_FALSE(r.step(health(Confidence::kLocalized), standing(t), t).active);
  t += 0.1;
  EXPECT_FALSE(r.step(health(Confidence::kUncertain), standing(t), t).active);
  t += o.uncertain_after_s;
  EXPECT_TRUE(r.step(health(Confidence::kUncertain), standing(t), t).request_sweep);
}

TEST(Relocalization, NoRoomToTurnHoldsTheRobotAndFailsSafely) {
  RelocalizeOptions o = on();
  o.timeout_s = 5.0;
  Relocalization r{o};
  double t = 1.0;
  robot::RobotState near = standing(t);
  RelocalizeOutput out;
  for (int k = 0; k < 60; ++k, t += 0.1) {
    near = standing(t);
    near.sonar.back() = {0.15, t};  // a wall 0.29 m to the right of the centre
    out = r.step(health(Confidence::kLost), near, t);
    EXPECT_DOUBLE_EQ(out.command.v, 0.0);
    EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
    EXPECT_FALSE(out.request_sweep);
  }
  EXPECT_EQ(out.phase, RelocalizePhase::kFailed);
  EXPECT_NE(std::string(r.why()).find("localization lost"), std::string::npos);
  EXPECT_TRUE(r.step(health(Confidence::kLocalized), standing(t), t).active);  // stays stopped
}

TEST(Relocalization, SweepsInARowWithoutBeingLocalizedEndTheRun) {
  RelocalizeOptions o = on();
  o.max_sweeps = 2;
  Relocalization r{o};
  double t = 0.0;
  std::uint64_t answered = 0;
  RelocalizeOutput out;
  for (int k = 0; k < 400 && out.phase != RelocalizePhase::kFailed; ++k, t += 0.1) {
    // Driving on between the sweeps (drive_between), as the loop does, lost and slow.
    robot::RobotState s = standing(t);
    s.odom.x = 0.05 * k;
    out = r.step(health(Confidence::kLost, answered), s, t);
    if (out.phase == RelocalizePhase::kTurning && !out.request_sweep) ++answered;
  }
  EXPECT_EQ(out.phase, RelocalizePhase::kFailed);
  EXPECT_EQ(r.sweeps(), 2u);
}

TEST(Relocalization, NoSecondSweepBeforeDrivingOn) {
  const RelocalizeOptions o = on();
  Relocalization r{o};
  double t = 0.0;
  std::uint64_t answered = 0;
  for (int k = 0; k < 300; ++k, t += 0.1) {
    const RelocalizeOutput& out = r.step(health(Confidence::kLost, answered), standing(t), t);
    if (out.phase == RelocalizePhase::kTurning && !out.request_sweep) ++answered;
  }
  EXPECT_EQ(r.sweeps(), 1u);  // standing still after the first: nothing new to learn
}

TEST(Relocalization, ValidateNamesTheBadField) {
  RelocalizeOptions o;
  o.turn_rate = 0.0;
  try {
    validate(o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("turn_rate"), std::string::npos);
  }
  o = RelocalizeOptions{};
  o.max_sweeps = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::daemon
