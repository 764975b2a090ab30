#include "p3dx/control/tracking_law.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/control/limits.hpp"
#include "p3dx/control/nearest_point.hpp"
#include "test_helpers.hpp"

namespace p3dx::control {
namespace {

using geometry::Pose2;

// The numbers below are worked out for b = 20 1/m^2, xi = 0.7.
TrackingLawParams withB20() {
  TrackingLawParams p;
  p.b = 20.0;
  p.xi = 0.7;
  return p;
}

TEST(LawGains, MatchTheFormulas) {
  const LawGains g = lawGains(0.3, 0.2, 20.0, 0.7);
  EXPECT_NEAR(g.k2, 6.0, 1e-12);  // b |v_ref|
  EXPECT_NEAR(g.k3, 2.0 * 0.7 * std::sqrt(0.04 + 20.0 * 0.09), 1e-12);
  EXPECT_NEAR(g.k3, 1.899052, 1e-6);
  EXPECT_DOUBLE_EQ(g.k1, g.k3);
  const LawGains back = lawGains(-0.3, 0.0, 20.0, 0.7);
  EXPECT_NEAR(back.k2, 6.0, 1e-12);  // |v_ref|
  const LawGains still = lawGains(0.0, 0.0, 20.0, 0.7);
  EXPECT_EQ(still.k2, 0.0);
  EXPECT_EQ(still.k3, 0.0);
}

TEST(Reference, FromSampleAndAtCruiseSpeed) {
  const trajectory::Sample q{1.0, 2.0, 3.0, 0.5, 0.1, 0.05, 0.5, 4.0};
  const Reference r = referenceFromSample(q);
  EXPECT_DOUBLE_EQ(r.v, 0.1);
  EXPECT_DOUBLE_EQ(r.omega, 0.05);
  const Reference c = cruiseReference(q, 0.3);
  EXPECT_DOUBLE_EQ(c.x, 2.0);
  EXPECT_DOUBLE_EQ(c.y, 3.0);
  EXPECT_DOUBLE_EQ(c.theta, 0.5);
  EXPECT_DOUBLE_EQ(c.v, 0.3);
  EXPECT_DOUBLE_EQ(c.omega, 0.15);                             // same curvature 0.5 1/m
  const Reference slow = boundedSpeedReference(q, 0.3, 0.05);  // q.v = 0.1 inside the bounds
  EXPECT_DOUBLE_EQ(slow.v, 0.1);
  EXPECT_DOUBLE_EQ(slow.omega, 0.05);
  EXPECT_DOUBLE_EQ(boundedSpeedReference(q, 0.08, 0.05).v, 0.08);
  EXPECT_DOUBLE_EQ(boundedSpeedReference(q, 0.3, 0.2).v, 0.2);
  EXPECT_DOUBLE_EQ(boundedSpeedReference(q, 0.3, 0.2).omega, 0.1);
  const Reference half = scaleReference(c, 0.5);
  EXPECT_DOUBLE_EQ(half.v, 0.15);
  EXPECT_DOUBLE_EQ(half.omega, 0.075);
}

TEST(TrackingErrors, AreInTheRobotFrame) {
  // Robot at (1, 1) heading +y; reference at (1, 2) heading +x: 1 m ahead, heading error -pi/2.
  const TrackingErrors e = trackingErrors({1.0, 2.0, 0.0, 0.3, 0.0}, {1.0, 1.0, geometry::kPi / 2});
  EXPECT_NEAR(e.e_x, 1.0, 1e-12);
  EXPECT_NEAR(e.e_y, 0.0, 1e-12);
  EXPECT_NEAR(e.e_theta, -geometry::kPi / 2, 1e-12);
  // Heading error wraps: 3 - (-3) = 6 rad -> 6 - 2 pi.
  EXPECT_NEAR(trackingErrors({0, 0, 3.0, 0, 0}, {0, 0, -3.0}).e_theta, 6.0 - 2 * geometry::kPi,
              1e-12);
}

TEST(TrackingLaw, RobotLeftOfThePathTurnsRight) {
  TrackingLawParams p = withB20();
  for (LawForm form : {LawForm::kLinear, LawForm::kNonlinear}) {
    p.form = form;
    const TrackingOutput out = trackingLaw({0, 0, 0, 0.3, 0}, {0, 0.2, 0}, p);
    EXPECT_LT(out.errors.e_y, 0.0);
    EXPECT_LT(out.command.omega, 0.0);
    EXPECT_NEAR(out.command.omega, -20.0 * 0.3 * 0.2, 1e-12);  // K2 e_y, e_theta = 0
    // Right of the path: turns left.
    EXPECT_GT(trackingLaw({0, 0, 0, 0.3, 0}, {0, -0.2, 0}, p).command.omega, 0.0);
  }
}

TEST(TrackingLaw, HeadingLeftOfTheReferenceTurnsRight) {
  const TrackingLawParams p = withB20();
  const TrackingOutput out = trackingLaw({0, 0, 0, 0.3, 0}, {0, 0, 0.3}, p);
  EXPECT_NEAR(out.errors.e_theta, -0.3, 1e-12);
  EXPECT_NEAR(out.command.omega, out.gains.k3 * -0.3, 1e-12);
  EXPECT_LT(out.command.omega, 0.0);
}

TEST(TrackingLaw, FeedForwardAndCruiseOnThePath) {
  TrackingLawParams p = withB20();
  p.turn_slowdown_omega = 0.0;
  p.heading_slowdown = false;  // the original's constant cruise
  const TrackingOutput out = trackingLaw({1, 2, 0.5, 0.3, 0.15}, {1, 2, 0.5}, p);
  EXPECT_DOUBLE_EQ(out.command.v, 0.3);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.15);
  // Constant cruise: v does not depend on the errors without K1.
  EXPECT_DOUBLE_EQ(trackingLaw({1, 2, 0.5, 0.3, 0.15}, {0.5, 2.2, 0.1}, p).command.v, 0.3);
}

TEST(TrackingLaw, HeadingSlowdownTurnsBeforeDrivingOn) {
  const TrackingLawParams p = withB20();  // heading_slowdown on
  const TrackingOutput small = trackingLaw({0, 0, 0, 0.3, 0}, {0, 0, 0.4}, p);
  EXPECT_NEAR(small.heading_scale, std::cos(0.4), 1e-12);
  EXPECT_NEAR(small.command.v, 0.3 * std::cos(0.4), 1e-12);
  // At a corner where the reference turned 90 deg or more: stop and turn.
  const TrackingOutput corner = trackingLaw({0, 0, 0, 0.3, 0}, {0, 0, 1.8}, p);
  EXPECT_DOUBLE_EQ(corner.command.v, 0.0);
  EXPECT_LT(corner.command.omega, 0.0);
}

TEST(TrackingLaw, K1TermAndSgnVref) {
  TrackingLawParams p = withB20();
  p.k1_enabled = true;
  p.heading_slowdown = false;
  // Reference 0.2 m ahead, heading error 0.1: v = v_ref cos(0.1) + K1 * 0.2.
  const TrackingOutput out = trackingLaw({0.2, 0, 0.1, 0.3, 0}, {0, 0, 0}, p);
  EXPECT_NEAR(out.command.v, 0.3 * std::cos(0.1) + out.gains.k1 * out.errors.e_x, 1e-9);
  // Reversing along a path: sgn(v_ref) flips the cross-track term.
  p.k1_enabled = false;
  const TrackingOutput rev = trackingLaw({0, 0, 0, -0.3, 0}, {0, 0.2, 0}, p);
  EXPECT_NEAR(rev.command.omega, p.b * 0.3 * -1.0 * -0.2, 1e-12);
}

TEST(TrackingLaw, NonlinearTermUsesSinc) {
  TrackingLawParams p = withB20();
  p.form = LawForm::kNonlinear;
  p.max_e_theta = 0.0;  // no cap
  const Pose2 pose{0, 0.2, 1.0};
  const TrackingOutput out = trackingLaw({0, 0, 0, 0.3, 0}, pose, p);
  const TrackingErrors& e = out.errors;
  EXPECT_NEAR(out.command.omega,
              20.0 * 0.3 * std::sin(e.e_theta) / e.e_theta * e.e_y + out.gains.k3 * e.e_theta,
              1e-12);
  EXPECT_DOUBLE_EQ(sinc(0.0), 1.0);
  EXPECT_NEAR(sinc(1e-5), std::sin(1e-5) / 1e-5, 1e-15);
}

TEST(TrackingLaw, ErrorsAreCapped) {
  TrackingLawParams p = withB20();  // caps 0.5 m, 0.8 rad
  const TrackingOutput out = trackingLaw({0, 0, 0, 0.3, 0}, {0, 2.0, 0}, p);
  EXPECT_NEAR(out.errors.e_y, -2.0, 1e-12);
  EXPECT_NEAR(out.capped.e_y, -0.5, 1e-12);
  EXPECT_NEAR(out.command.omega, 6.0 * -0.5, 1e-12);
  p.max_e_y = 0.0;  // disabled
  EXPECT_NEAR(trackingLaw({0, 0, 0, 0.3, 0}, {0, 2.0, 0}, p).command.omega, -12.0, 1e-12);
}

TEST(TrackingLaw, SlowsDownInSharpTurnsAndCompensatesOmega) {
  TrackingLawParams p = withB20();  // slow down above 0.5 rad/s, not below 0.5
  const TrackingOutput out = trackingLaw({0, 0, 0, 0.3, 0.8}, {0, 0, 0}, p);
  EXPECT_NEAR(out.turn_scale, 0.625, 1e-12);
  EXPECT_NEAR(out.command.v, 0.3 * 0.625, 1e-12);
  EXPECT_NEAR(out.command.omega, 0.8 * 0.625, 1e-12);  // same curvature
  EXPECT_NEAR(trackingLaw({0, 0, 0, 0.3, 2.0}, {0, 0, 0}, p).turn_scale, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(trackingLaw({0, 0, 0, 0.3, 0.4}, {0, 0, 0}, p).turn_scale, 1.0);
  p.omega_compensation = 0.1;
  EXPECT_NEAR(trackingLaw({0, 0, 0, 0.3, 0.4}, {0, 0, 0}, p).command.omega, 0.44, 1e-12);
  EXPECT_NEAR(trackingLaw({0, 0, 0, 0.3, 0.05}, {0, 0, 0}, p).command.omega, 0.05, 1e-12);
}

TEST(TrackingLaw, TurnInhibitDropsOnlyThatSidesFeedback) {
  const TrackingLawParams p = withB20();
  // Right of the path: the law wants to turn left; no_left forbids the correction.
  TurnInhibit no_left;
  no_left.no_left = true;
  const TrackingOutput held = trackingLaw({0, 0, 0, 0.3, 0.1}, {0, -0.2, 0}, p, no_left);
  EXPECT_DOUBLE_EQ(held.omega_feedback, 0.0);
  EXPECT_DOUBLE_EQ(held.command.omega, 0.1);  // feed-forward kept
  // A correction to the right is still allowed.
  EXPECT_LT(trackingLaw({0, 0, 0, 0.3, 0}, {0, 0.2, 0}, p, no_left).command.omega, 0.0);
}

// Closed loop: the law at 10 Hz (zero-order hold) on an exact unicycle integrated at 100 Hz,
// with the P3-DX command limits. Returns the errors at every control step.
struct LoopRun {
  std::vector<TrackingErrors> errors;
};

LoopRun closedLoop(const trajectory::Trajectory& ref, Pose2 pose, const TrackingLawParams& p,
                   bool time_indexed, double duration) {
  LoopRun run;
  NearestPointState np;
  const NearestPointParams np_params;
  const VelocityLimits limits;
  Twist last;
  const double dt = 0.1;
  const auto steps = static_cast<int>(duration / dt);
  std::size_t hint = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    std::size_t i;
    if (time_indexed) {
      i = hint = timeIndex(ref, t, hint);
    } else {
      np = nearestPoint(np, ref, pose, np_params).state;
      i = np.index;
    }
    const TrackingOutput out = trackingLaw(referenceFromSample(ref[i]), pose, p);
    // Errors measured against the reference's own definition of "on track".
    run.errors.push_back(out.errors);
    last = applyLimits(out.command, last, dt, limits);
    for (int j = 0; j < 10; ++j) pose = test::integrate(pose, last, dt / 10);
  }
  return run;
}

double maxAbsAfter(const LoopRun& run, std::size_t from, double TrackingErrors::*field) {
  double m = 0.0;
  for (std::size_t i = from; i < run.errors.size(); ++i) {
    m = std::max(m, std::abs(run.errors[i].*field));
  }
  return m;
}

class Convergence : public ::testing::TestWithParam<LawForm> {};

TEST_P(Convergence, FromLateralOffsetOnALine) {
  TrackingLawParams p;
  p.form = GetParam();
  const auto ref = test::straightLine(0.3, 0.1, 60.0);
  const LoopRun run = closedLoop(ref, {0.0, 0.5, 0.0}, p, false, 40.0);
  EXPECT_NEAR(std::abs(run.errors.front().e_y), 0.5, 1e-9);
  // Converged after 15 s (150 steps) and stays converged.
  EXPECT_LT(maxAbsAfter(run, 150, &TrackingErrors::e_y), 0.01);
  EXPECT_LT(maxAbsAfter(run, 150, &TrackingErrors::e_theta), 0.01);
  // Well damped: the overshoot to the other side is small.
  double overshoot = 0.0;
  for (const auto& e : run.errors) overshoot = std::max(overshoot, e.e_y);  // e_y > 0: right
  EXPECT_LT(overshoot, 0.1);
}

TEST_P(Convergence, FromHeadingOffsetOnALine) {
  TrackingLawParams p;
  p.form = GetParam();
  const auto ref = test::straightLine(0.3, 0.1, 60.0);
  const LoopRun run = closedLoop(ref, {0.0, 0.0, 0.6}, p, false, 40.0);
  EXPECT_LT(maxAbsAfter(run, 150, &TrackingErrors::e_y), 0.01);
  EXPECT_LT(maxAbsAfter(run, 150, &TrackingErrors::e_theta), 0.01);
}

TEST_P(Convergence, FromOffsetsOnACircle) {
  TrackingLawParams p;
  p.form = GetParam();
  const auto ref = test::circle(2.0, 0.3, 0.1, 120.0);
  // 0.3 m outside the circle, heading 0.3 rad off.
  const LoopRun run = closedLoop(ref, {2.3, 0.0, geometry::kPi / 2 + 0.3}, p, false, 60.0);
  EXPECT_LT(maxAbsAfter(run, 200, &TrackingErrors::e_y), 0.01);
  EXPECT_LT(maxAbsAfter(run, 200, &TrackingErrors::e_theta), 0.02);
}

TEST_P(Convergence, TimeIndexedWithK1OnACircle) {
  TrackingLawParams p;
  p.form = GetParam();
  p.k1_enabled = true;
  const auto ref = test::circle(2.0, 0.3, 0.1, 120.0);
  // Behind the reference and inside the circle: K1 closes the along-track gap too.
  const LoopRun run = closedLoop(ref, {1.9, -0.3, geometry::kPi / 2}, p, true, 60.0);
  EXPECT_GT(std::hypot(run.errors.front().e_x, run.errors.front().e_y), 0.3);
  EXPECT_LT(maxAbsAfter(run, 300, &TrackingErrors::e_x), 0.03);
  EXPECT_LT(maxAbsAfter(run, 300, &TrackingErrors::e_y), 0.03);
  EXPECT_LT(maxAbsAfter(run, 300, &TrackingErrors::e_theta), 0.03);
}

INSTANTIATE_TEST_SUITE_P(BothForms, Convergence,
                         ::testing::Values(LawForm::kLinear, LawForm::kNonlinear));

}  // namespace
}  // namespace p3dx::control
