#include "p3dx/trajectory/time_parameterization.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "p3dx/geometry/pose2.hpp"

namespace p3dx::trajectory {
namespace {

using geometry::kPi;
using geometry::wrapAngle;

// The invariants every trajectory must satisfy, whatever the path.
void expectWithinLimits(const Trajectory& traj, const TimingParams& p) {
  ASSERT_GE(traj.size(), 2u);
  EXPECT_EQ(traj.front().t, 0.0);
  EXPECT_EQ(traj.front().v, 0.0);
  EXPECT_EQ(traj.back().v, 0.0);
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const Sample& s = traj[i];
    EXPECT_GE(s.v, 0.0);
    EXPECT_LE(s.v, p.speed + 1e-12);
    EXPECT_LE(std::abs(s.omega), p.max_omega + 1e-12) << "sample " << i;
    EXPECT_GT(s.theta, -kPi - 1e-12);
    EXPECT_LE(s.theta, kPi + 1e-12);
    if (i + 1 < traj.size()) {
      const Sample& n = traj[i + 1];
      ASSERT_GT(n.t, s.t);
      EXPECT_LE(n.t - s.t, p.dt + 1e-9);
      if (i + 2 < traj.size()) {
        EXPECT_NEAR(n.t - s.t, p.dt, 1e-9);
      }
      EXPECT_LE(std::abs(n.v - s.v) / (n.t - s.t), p.max_accel + 1e-9) << "sample " << i;
      EXPECT_GE(n.s, s.s - 1e-12);
      // Positions move at most as far as the speed allows (arc length on the fine grid is
      // a sum of chords, good to ~0.1% in tight turns).
      EXPECT_LE(std::hypot(n.x - s.x, n.y - s.y), p.speed * (n.t - s.t) * 1.002);
    }
    if (i > 0 && i + 1 < traj.size()) {
      // omega is the central difference of the (unwrapped) theta samples.
      const double dth = wrapAngle(traj[i + 1].theta - traj[i - 1].theta);
      EXPECT_NEAR(s.omega, dth / (traj[i + 1].t - traj[i - 1].t), 1e-5) << "sample " << i;
    }
    if (s.v > 0.0) {
      EXPECT_NEAR(s.curvature, s.omega / s.v, 1e-9 * (1 + std::abs(s.curvature)));
    }
  }
}

TEST(TimeParameterization, StraightLineRampsCruisesAndStops) {
  const PathCurve c({{0, 0}, {1, 1}, {3, 3}}, InterpMethod::kPchip);
  const TimingParams p;
  const Trajectory traj = timeParameterize(c, p);
  expectWithinLimits(traj, p);
  const double length = 3.0 * std::sqrt(2.0);
  // Trapezoid: L / v + v / a.
  EXPECT_NEAR(traj.back().t, length / p.speed + p.speed / p.max_accel, 0.02);
  EXPECT_NEAR(traj.back().s, length, 1e-6);
  EXPECT_NEAR(traj.back().x, 3.0, 1e-12);
  EXPECT_NEAR(traj.back().y, 3.0, 1e-12);
  double vmax = 0.0;
  for (const Sample& s : traj) {
    vmax = std::max(vmax, s.v);
    EXPECT_NEAR(s.theta, kPi / 4.0, 1e-9);
    EXPECT_NEAR(s.omega, 0.0, 1e-9);
    EXPECT_NEAR(s.x, s.y, 1e-9);
  }
  EXPECT_NEAR(vmax, p.speed, 1e-9);
}

TEST(TimeParameterization, PchipCornerTurnsInPlaceWithinOmega) {
  // An axis-aligned 90-degree corner: pchip has r'(u) = 0 at the corner knot, so the tangent
  // jumps there and the robot must stop and turn in place.
  const PathCurve c({{0, 0}, {2, 0}, {2, 2}}, InterpMethod::kPchip);
  TimingParams p;
  p.max_omega = 0.5;
  const Trajectory traj = timeParameterize(c, p);
  expectWithinLimits(traj, p);
  bool turned_in_place = false;
  for (std::size_t i = 1; i + 1 < traj.size(); ++i) {
    if (traj[i].v == 0.0 && std::abs(traj[i].omega) > 0.4) {
      turned_in_place = true;
      EXPECT_NEAR(traj[i].x, 2.0, 1e-9);
      EXPECT_NEAR(traj[i].y, 0.0, 1e-9);
    }
  }
  EXPECT_TRUE(turned_in_place);
  EXPECT_NEAR(traj.front().theta, 0.0, 1e-9);
  EXPECT_NEAR(traj.back().theta, kPi / 2.0, 1e-9);
  // The turn takes at least (pi / 2) / max_omega.
  EXPECT_GT(traj.back().t, 4.0 / p.speed + kPi / 2.0 / p.max_omega);
}

TEST(TimeParameterization, ThetaIsTheHeadingOfMotion) {
  const PathCurve c({{0, 0}, {1, 0.5}, {2, -0.5}, {3, 1.0}, {4.5, 0.0}}, InterpMethod::kSpline);
  const TimingParams p;
  const Trajectory traj = timeParameterize(c, p);
  expectWithinLimits(traj, p);
  for (std::size_t i = 1; i + 1 < traj.size(); ++i) {
    const double dx = traj[i + 1].x - traj[i - 1].x;
    const double dy = traj[i + 1].y - traj[i - 1].y;
    if (std::hypot(dx, dy) < 0.02) continue;
    EXPECT_NEAR(wrapAngle(std::atan2(dy, dx) - traj[i].theta), 0.0, 0.05) << "sample " << i;
  }
}

TEST(TimeParameterization, TightCurvesLowerTheSpeed) {
  // Knots on a circle of radius 0.3 m: v <= max_omega * R where the robot follows the circle.
  std::vector<Eigen::Vector2d> knots;
  const double r = 0.3;
  for (int k = 0; k <= 16; ++k) {
    const double a = 2.0 * kPi * 0.75 * k / 16.0;
    knots.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  const PathCurve c(knots, InterpMethod::kSpline);
  TimingParams p;
  p.speed = 0.6;
  p.max_accel = 1.0;
  const Trajectory traj = timeParameterize(c, p);
  expectWithinLimits(traj, p);
  for (const Sample& s : traj) EXPECT_LE(s.v, p.max_omega * r * 1.05);
  double vmax = 0.0;
  for (const Sample& s : traj) vmax = std::max(vmax, s.v);
  EXPECT_GT(vmax, 0.8 * p.max_omega * r);  // but not needlessly slow
}

TEST(TimeParameterization, ReversalTurnsHalfAround) {
  // Out and back: the pchip cusp at the far knot becomes an in-place half turn.
  const PathCurve c({{0, 0}, {1, 0}, {0.2, 0}}, InterpMethod::kPchip);
  const TimingParams p;
  const Trajectory traj = timeParameterize(c, p);
  expectWithinLimits(traj, p);
  EXPECT_NEAR(std::abs(traj.back().theta), kPi, 1e-6);
  double xmax = 0.0;
  for (const Sample& s : traj) xmax = std::max(xmax, s.x);
  EXPECT_NEAR(xmax, 1.0, 1e-9);
}

TEST(TimeParameterization, RejectsBadLimits) {
  const PathCurve c({{0, 0}, {1, 0}}, InterpMethod::kPchip);
  TimingParams p;
  p.dt = 0.0;
  EXPECT_THROW(timeParameterize(c, p), std::invalid_argument);
  p = TimingParams{};
  p.max_omega = -1.0;
  EXPECT_THROW(timeParameterize(c, p), std::invalid_argument);
  p = TimingParams{};
  p.speed = NAN;
  EXPECT_THROW(timeParameterize(c, p), std::invalid_argument);
}

TEST(PathCurve, UsesChordLengthAndDropsDuplicates) {
  const PathCurve c({{0, 0}, {3, 4}, {3, 4}, {3, 5}}, InterpMethod::kPchip);
  ASSERT_EQ(c.knots().size(), 3u);
  EXPECT_NEAR(c.knotParams()[1], 5.0, 1e-12);
  EXPECT_NEAR(c.endParam(), 6.0, 1e-12);
  EXPECT_NEAR((c.position(5.0) - Eigen::Vector2d(3, 4)).norm(), 0.0, 1e-12);
  EXPECT_THROW(PathCurve({{1, 1}, {1, 1}}, InterpMethod::kPchip), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::trajectory
