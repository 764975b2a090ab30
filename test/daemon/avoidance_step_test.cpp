// The avoidance step's pure pieces: the part of a detour that leaves the plan it replaced.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/daemon/avoidance_step.hpp"

namespace p3dx::daemon {
namespace {

// A straight path along y = 0 from x0 to x1, a sample every 0.05 m, with `bump(x)` added to y.
template <class Bump>
trajectory::Trajectory path(double x0, double x1, Bump bump) {
  trajectory::Trajectory t;
  double s = 0.0;
  for (double x = x0; x <= x1 + 1e-9; x += 0.05) {
    trajectory::Sample p;
    p.x = x;
    p.y = bump(x);
    if (!t.empty()) s += std::hypot(p.x - t.back().x, p.y - t.back().y);
    p.s = s;
    t.push_back(p);
  }
  return t;
}

TEST(DetourPart, FromWhereItLeavesTheOldPlanToWhereItRejoinsIt) {
  const trajectory::Trajectory old = path(0.0, 20.0, [](double) { return 0.0; });
  // From x = 2 round something at x = 5 (0.5 m aside) and back on the old plan by x = 8.
  const trajectory::Trajectory detour = path(2.0, 20.0, [](double x) {
    return x > 3.0 && x < 7.0 ? 0.5 * std::sin(3.14159265 * (x - 3.0) / 4.0) : 0.0;
  });
  double rejoin_s = -1.0;
  const std::vector<Eigen::Vector2d> part = detourPart(detour, old, 40, 0.1, 0.05, 30.0, rejoin_s);
  ASSERT_GT(part.size(), 30u);
  EXPECT_NEAR(part.front().x(), 3.0, 0.2);  // the last point on the old plan before it leaves
  EXPECT_NEAR(part.back().x(), 7.0, 0.2);   // the first one back on it
  double max_y = 0.0;
  for (std::size_t i = 1; i < part.size(); ++i) {
    max_y = std::max(max_y, part[i].y());
    EXPECT_LT((part[i] - part[i - 1]).norm(), 0.2) << i;
  }
  EXPECT_NEAR(max_y, 0.5, 0.02);
  // The rejoin's arc length on the detour: the robot is past it from x = 7 on.
  EXPECT_GT(rejoin_s, 5.0);
  EXPECT_LT(rejoin_s, 5.6);
}

TEST(DetourPart, APathThatNeverLeavesHasNoDetourAndOneThatNeverRejoinsIsCut) {
  const trajectory::Trajectory old = path(0.0, 20.0, [](double) { return 0.0; });
  double rejoin_s = -1.0;
  EXPECT_TRUE(detourPart(old, old, 0, 0.1, 0.05, 30.0, rejoin_s).empty());
  // Leaves at x = 1 and stays 1 m aside: cut at max_length (5 m).
  const trajectory::Trajectory away =
      path(0.0, 20.0, [](double x) { return x > 1.0 ? std::min(1.0, x - 1.0) : 0.0; });
  const std::vector<Eigen::Vector2d> part = detourPart(away, old, 0, 0.1, 0.05, 5.0, rejoin_s);
  ASSERT_FALSE(part.empty());
  EXPECT_NEAR(part.front().x(), 1.0, 0.1);
  EXPECT_LE(rejoin_s, 5.0 + 1e-9);
  EXPECT_GT(rejoin_s, 4.8);
}

}  // namespace
}  // namespace p3dx::daemon
