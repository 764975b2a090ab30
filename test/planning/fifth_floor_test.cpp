// The project's own map: every leg of the mission plans with the default quadtree (10-px
// cells), and the shortened path stays in free configuration space.

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/map/config_space.hpp"
#include "p3dx/planning/path_planner.hpp"

namespace p3dx::planning {
namespace {

std::vector<Eigen::Vector2d> readMission(const std::string& path) {
  std::ifstream in(path);
  std::vector<Eigen::Vector2d> out;
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ss(line);
    double x = 0, y = 0;
    if (ss >> x >> y) out.emplace_back(x, y);
  }
  return out;
}

TEST(FifthFloor, EveryLegPlansWithTheDefaultQuadtree) {
  const std::string dir = std::string(P3DX_SOURCE_DIR) + "/maps/";
  if (!std::ifstream(dir + "fifth_floor.yaml")) GTEST_SKIP() << "maps/fifth_floor.yaml missing";
  const map::ConfigSpace cs(map::loadMap(dir + "fifth_floor.yaml"), map::ConfigSpaceParams{});
  const std::vector<Eigen::Vector2d> wp = readMission(dir + "fifth_floor_mission.txt");
  ASSERT_GE(wp.size(), 2u);
  auto planner = makeQuadtreePlanner(cs, 10);
  for (std::size_t i = 1; i < wp.size(); ++i) {
    SCOPED_TRACE(::testing::Message() << "leg " << i);
    const LegResult r = planner->plan(wp[i - 1], wp[i]);
    ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
    EXPECT_EQ(r.points.front(), wp[i - 1]);
    EXPECT_EQ(r.points.back(), wp[i]);
    const std::vector<Eigen::Vector2d> s = shortenPath(cs, r.points);
    for (const auto* path : {&r.points, &s}) {
      for (std::size_t k = 1; k < path->size(); ++k) {
        EXPECT_TRUE(cs.segmentFree((*path)[k - 1], (*path)[k])) << "segment " << k;
      }
    }
  }
}

}  // namespace
}  // namespace p3dx::planning
