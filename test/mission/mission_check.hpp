#pragma once
// Shared checks of a planned mission: the invariants every planner and interpolation must keep.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/map/config_space.hpp"
#include "p3dx/mission/mission.hpp"

namespace p3dx::mission::testing {

inline void expectValidMission(const map::ConfigSpace& cspace,
                               const std::vector<Eigen::Vector2d>& waypoints,
                               const MissionResult& r, const MissionOptions& o) {
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.error.empty());
  const trajectory::Trajectory& traj = r.trajectory;
  ASSERT_GE(traj.size(), 2u);
  // The paths start and end exactly at the waypoints and hold them in order.
  ASSERT_FALSE(r.raw_path.empty());
  EXPECT_EQ(r.raw_path.front(), waypoints.front());
  EXPECT_EQ(r.raw_path.back(), waypoints.back());
  std::size_t k = 0;
  for (const Eigen::Vector2d& w : waypoints) {
    while (k < r.path.size() && (r.path[k] - w).norm() > 1e-9) ++k;
    ASSERT_LT(k, r.path.size()) << "waypoint " << w.transpose() << " missing from the path";
  }
  EXPECT_GT(r.path_length_m, 0.0);
  EXPECT_NEAR(traj.front().x, waypoints.front().x(), 1e-9);
  EXPECT_NEAR(traj.front().y, waypoints.front().y(), 1e-9);
  EXPECT_NEAR(traj.back().x, waypoints.back().x(), 1e-9);
  EXPECT_NEAR(traj.back().y, waypoints.back().y(), 1e-9);
  EXPECT_EQ(traj.front().t, 0.0);
  const double radius = cspace.params().robot_radius;
  int clearance_failures = 0;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const trajectory::Sample& s = traj[i];
    const double c = cspace.clearanceAt({s.x, s.y});
    if (c < radius && ++clearance_failures < 5) {
      ADD_FAILURE() << "sample " << i << " at (" << s.x << ", " << s.y << ") has clearance " << c
                    << " m < robot radius " << radius << " m";
    }
    EXPECT_GE(s.v, 0.0);
    EXPECT_LE(s.v, o.speed + 1e-9);
    EXPECT_LE(std::abs(s.omega), o.max_omega + 1e-9) << "sample " << i;
    if (i + 1 < traj.size()) {
      const trajectory::Sample& n = traj[i + 1];
      ASSERT_GT(n.t, s.t) << "t not strictly increasing at sample " << i;
      EXPECT_LE(n.t - s.t, o.dt + 1e-9);
      EXPECT_LE(std::abs(n.v - s.v) / (n.t - s.t), o.max_accel + 1e-6) << "sample " << i;
    }
  }
  EXPECT_EQ(clearance_failures, 0);
  // Every waypoint is passed, in order: within 5 cm of a sample, at increasing sample indices.
  std::size_t idx = 0;
  for (std::size_t w = 0; w < waypoints.size(); ++w) {
    while (idx < traj.size() &&
           std::hypot(traj[idx].x - waypoints[w].x(), traj[idx].y - waypoints[w].y()) > 0.05) {
      ++idx;
    }
    ASSERT_LT(idx, traj.size()) << "waypoint " << w + 1 << " not visited in order";
  }
}

}  // namespace p3dx::mission::testing
