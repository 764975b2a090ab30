#include "p3dx/control/limits.hpp"

#include <gtest/gtest.h>

namespace p3dx::control {
namespace {

TEST(Limits, ClampsMagnitudes) {
  VelocityLimits l;
  l.preserve_curvature = false;
  const Twist out = applyLimits({1.0, -3.0}, {0.0, 0.0}, 0.0, l);
  EXPECT_DOUBLE_EQ(out.v, 0.6);
  EXPECT_DOUBLE_EQ(out.omega, -1.2);
  EXPECT_DOUBLE_EQ(applyLimits({-1.0, 0.5}, {}, 0.0, l).v, -0.6);
}

TEST(Limits, PreservesCurvatureWhenOmegaSaturates) {
  const VelocityLimits l;  // omega_max 1.2
  const Twist out = applyLimits({0.3, 2.4}, {0.3, 2.4}, 0.0, l);
  EXPECT_DOUBLE_EQ(out.omega, 1.2);
  EXPECT_DOUBLE_EQ(out.v, 0.15);  // v / omega = 0.125 m kept
}

TEST(Limits, ClampsAccelerations) {
  const VelocityLimits l;  // 0.5 m/s^2, 2.5 rad/s^2
  const Twist out = applyLimits({0.6, 1.0}, {0.0, 0.0}, 0.1, l);
  EXPECT_NEAR(out.v, 0.05, 1e-12);
  EXPECT_NEAR(out.omega, 0.25, 1e-12);
  const Twist brake = applyLimits({0.0, -1.0}, {0.3, 0.5}, 0.1, l);
  EXPECT_NEAR(brake.v, 0.25, 1e-12);
  EXPECT_NEAR(brake.omega, 0.25, 1e-12);
  // Within the limits nothing changes.
  const Twist small = applyLimits({0.32, 0.55}, {0.3, 0.5}, 0.1, l);
  EXPECT_DOUBLE_EQ(small.v, 0.32);
  EXPECT_DOUBLE_EQ(small.omega, 0.55);
}

}  // namespace
}  // namespace p3dx::control
