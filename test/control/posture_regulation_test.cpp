#include "p3dx/control/posture_regulation.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace p3dx::control {
namespace {

using geometry::Pose2;

TEST(PostureRegulation, PolarCoordinates) {
  // Goal at (1, 1) heading +x; robot at the origin heading +y.
  const PostureOutput out = postureRegulation({1, 1, 0}, {0, 0, geometry::kPi / 2}, {});
  EXPECT_NEAR(out.error.rho, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(out.error.alpha, -geometry::kPi / 4, 1e-12);
  EXPECT_NEAR(out.error.phi, geometry::kPi / 4, 1e-12);
  EXPECT_NEAR(out.heading_error, -geometry::kPi / 2, 1e-12);
}

TEST(PostureRegulation, GoalAheadDrivesStraight) {
  const PostureParams p;
  const PostureOutput out = postureRegulation({0.5, 0, 0}, {0, 0, 0}, p);
  EXPECT_NEAR(out.command.v, p.k_rho * 0.5, 1e-12);
  EXPECT_NEAR(out.command.omega, 0.0, 1e-12);
}

TEST(PostureRegulation, NoReverseWhenForbidden) {
  PostureParams p;
  p.allow_reverse = false;
  EXPECT_GE(postureRegulation({-1, 0, 0}, {0, 0, 0}, p).command.v, 0.0);
  p.allow_reverse = true;
  EXPECT_LT(postureRegulation({-1, 0, 0}, {0, 0, 0}, p).command.v, 0.0);
}

// Closed loop from several poses: reaches the goal position and heading.
TEST(PostureRegulation, ConvergesToTheGoalPose) {
  const PostureParams p;
  const Pose2 goal{10.5, 9.5, geometry::kPi / 2};
  const Pose2 starts[] = {{10.0, 8.8, geometry::kPi / 2},
                          {11.0, 9.0, 0.0},
                          {10.5, 9.0, geometry::kPi / 2 + 0.5},
                          {9.8, 10.0, -geometry::kPi / 2}};
  for (const Pose2& start : starts) {
    Pose2 pose = start;
    for (int k = 0; k < 600; ++k) {  // 60 s at 10 Hz
      const Twist u = postureRegulation(goal, pose, p).command;
      for (int j = 0; j < 10; ++j) pose = test::integrate(pose, u, 0.01);
    }
    EXPECT_LT(std::hypot(pose.x - goal.x, pose.y - goal.y), 0.03)
        << "from " << start.x << " " << start.y << " " << start.theta;
    EXPECT_LT(std::abs(geometry::wrapAngle(pose.theta - goal.theta)), 0.05)
        << "from " << start.x << " " << start.y << " " << start.theta;
  }
}

}  // namespace
}  // namespace p3dx::control
