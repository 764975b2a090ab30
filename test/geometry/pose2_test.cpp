#include "p3dx/geometry/pose2.hpp"

#include <gtest/gtest.h>

namespace p3dx::geometry {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(2.0 * kPi + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(-2.0 * kPi - 0.5), -0.5, 1e-12);
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  const Pose2 p{1.5, -2.0, 0.7};
  const Pose2 id = compose(p, inverse(p));
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
}

TEST(Pose2, ComposeRotatesTheChildOffset) {
  const Pose2 r = compose({1.0, 1.0, kPi / 2.0}, {2.0, 0.0, 0.0});
  EXPECT_NEAR(r.x, 1.0, 1e-12);
  EXPECT_NEAR(r.y, 3.0, 1e-12);
  EXPECT_NEAR(r.theta, kPi / 2.0, 1e-12);
}

TEST(Pose2, BetweenRecoversRelativePose) {
  const Pose2 a{1.0, 2.0, 0.3};
  const Pose2 rel{0.5, -0.2, 0.1};
  const Pose2 b = compose(a, rel);
  const Pose2 back = between(a, b);
  EXPECT_NEAR(back.x, rel.x, 1e-12);
  EXPECT_NEAR(back.y, rel.y, 1e-12);
  EXPECT_NEAR(back.theta, rel.theta, 1e-12);
}

}  // namespace
}  // namespace p3dx::geometry
