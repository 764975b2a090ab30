#include "p3dx/sim/odometry_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "p3dx/sim/kinematics.hpp"

namespace p3dx::sim {
namespace {

using geometry::kPi;

// Turns in place by about `angle` at `omega`; returns the odometry's unwrapped heading over
// the true angle turned.
double turnInPlace(const OdometryErrorParams& p, double angle, double omega) {
  Odometer odo(kP3dxWheelbase, p, 1);
  const double dt = 0.01;
  const int n = static_cast<int>(std::lround(angle / omega / dt));
  double heading = 0.0;
  for (int i = 0; i < n; ++i) {
    const double before = odo.pose().theta;
    odo.step(0.0, omega, dt);
    heading += geometry::wrapAngle(odo.pose().theta - before);
  }
  return heading / (n * omega * dt);
}

TEST(OdometryModel, NoErrorTurnsExactly) {
  EXPECT_NEAR(turnInPlace({}, 2.0 * kPi, 0.5), 1.0, 1e-12);
}

TEST(OdometryModel, WheelbaseErrorScalesTheTurns) {
  OdometryErrorParams p;
  p.wheelbase_error = -0.01;  // the firmware believes the wheels 1% closer: over-counts turns
  EXPECT_NEAR(turnInPlace(p, 2.0 * kPi, 0.5), 1.0 / 0.99, 1e-12);
}

TEST(OdometryModel, SlipGrowsWithTheTurnRate) {
  OdometryErrorParams p;
  p.turn_slip = 0.02;
  EXPECT_NEAR(turnInPlace(p, 2.0 * kPi, 0.5), 1.01, 1e-12);
  EXPECT_NEAR(turnInPlace(p, 2.0 * kPi, 1.0), 1.02, 1e-12);
}

TEST(OdometryModel, RadiusMismatchCurvesAStraightLine) {
  OdometryErrorParams p;
  p.right_radius_error = 0.001;
  Odometer odo(kP3dxWheelbase, p, 1);
  for (int i = 0; i < 1000; ++i) odo.step(0.5, 0.0, 0.01);  // 5 m straight
  // The right wheel reads 0.1% more: the odometry turns left by 5 * 0.001 / wheelbase.
  EXPECT_NEAR(odo.pose().theta, 5.0 * 0.001 / kP3dxWheelbase, 1e-4);
  EXPECT_NEAR(odo.rightTravel() - odo.leftTravel(), 0.005, 1e-9);
}

TEST(OdometryModel, NoiseIsSeeded) {
  const OdometryErrorParams p = odometryErrorPreset(OdometryErrorKind::kNominal);
  Odometer a(kP3dxWheelbase, p, 5), b(kP3dxWheelbase, p, 5), c(kP3dxWheelbase, p, 6);
  for (int i = 0; i < 500; ++i) {
    a.step(0.4, 0.1, 0.01);
    b.step(0.4, 0.1, 0.01);
    c.step(0.4, 0.1, 0.01);
  }
  EXPECT_EQ(a.pose().x, b.pose().x);
  EXPECT_NE(a.pose().x, c.pose().x);
}

TEST(OdometryModel, ProfilesParseAndPrint) {
  OdometryErrorKind k = OdometryErrorKind::kNone;
  EXPECT_TRUE(parseOdometryErrorKind("field", k));
  EXPECT_EQ(k, OdometryErrorKind::kField);
  EXPECT_EQ(toString(k), "field");
  EXPECT_FALSE(parseOdometryErrorKind("Field", k));
  EXPECT_EQ(k, OdometryErrorKind::kField);
  const OdometryErrorParams none = odometryErrorPreset(OdometryErrorKind::kNone);
  EXPECT_EQ(none.wheel_noise, 0.0);
  EXPECT_GT(odometryErrorPreset(OdometryErrorKind::kNominal).wheel_noise, 0.0);
  EXPECT_NE(odometryErrorPreset(OdometryErrorKind::kField).wheelbase_error, 0.0);
  EXPECT_THROW(Odometer(0.0, none, 1), std::invalid_argument);
}

}  // namespace
}  // namespace p3dx::sim
