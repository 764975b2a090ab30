// The project's maps (maps/, made by scripts/make_fifth_floor.py) as the map module loads them:
// size and semantics, the mission's waypoints free in configuration space with room to spare,
// the lab door and the corridors open after inflation.

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "p3dx/map/config_space.hpp"
#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::map {
namespace {

const std::string kMaps = std::string(P3DX_SOURCE_DIR) + "/maps/";

std::vector<Eigen::Vector2d> readMission(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<Eigen::Vector2d> out;
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ss(line);
    double x, y;
    if (ss >> x >> y) out.emplace_back(x, y);
  }
  return out;
}

TEST(FifthFloorMap, LoadsWithItsYaml) {
  const OccupancyGrid g = loadMap(kMaps + "fifth_floor.yaml");
  EXPECT_EQ(g.width(), 800);
  EXPECT_EQ(g.height(), 500);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.05);
  EXPECT_EQ(g.at(0, 0), CellState::kUnknown);  // outside the building
  int col, row;
  ASSERT_TRUE(g.worldToCell({20.0, 5.5}, col, row));  // south corridor
  EXPECT_EQ(g.at(col, row), CellState::kFree);
  ASSERT_TRUE(g.worldToCell({0.55, 10.0}, col, row));  // outer wall
  EXPECT_EQ(g.at(col, row), CellState::kOccupied);
}

TEST(FifthFloorMap, MissionWaypointsHaveRoomInConfigurationSpace) {
  const ConfigSpace cs(loadMap(kMaps + "fifth_floor.yaml"), ConfigSpaceParams{});
  const auto wps = readMission(kMaps + "fifth_floor_mission.txt");
  ASSERT_GE(wps.size(), 10u);
  for (std::size_t i = 0; i < wps.size(); ++i) {
    EXPECT_TRUE(cs.isFreeAt(wps[i])) << "waypoint " << i + 1;
    EXPECT_GE(cs.clearanceAt(wps[i]), 0.45) << "waypoint " << i + 1;
  }
  // Starts and ends in the lab (x 6.55..14.55, y 6.55..12.55), visits the four corners.
  auto inLab = [](const Eigen::Vector2d& p) {
    return p.x() > 6.55 && p.x() < 14.55 && p.y() > 6.55 && p.y() < 12.55;
  };
  EXPECT_TRUE(inLab(wps.front()));
  EXPECT_TRUE(inLab(wps.back()));
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(34.5, 5.5), Eigen::Vector2d(34.5, 19.5),
                                   Eigen::Vector2d(5.5, 19.5), Eigen::Vector2d(5.5, 5.5)}) {
    bool visited = false;
    for (const auto& w : wps) visited = visited || (w - c).norm() < 1e-9;
    EXPECT_TRUE(visited) << c.transpose();
  }
}

TEST(FifthFloorMap, LabDoorAndCorridorsStayOpenAfterInflation) {
  const ConfigSpace cs(loadMap(kMaps + "fifth_floor.yaml"), ConfigSpaceParams{});
  // Through the door, from inside the lab to the corridor centre line.
  EXPECT_TRUE(cs.segmentFree({10.5, 7.2}, {10.5, 5.5}));
  // The door is a real 0.9 m door (x 10.05..10.95): the wall is there just beside it ...
  const OccupancyGrid& g = cs.grid();
  auto state = [&g](double x, double y) {
    int c = 0;
    int r = 0;
    EXPECT_TRUE(g.worldToCell({x, y}, c, r));
    return g.at(c, r);
  };
  EXPECT_EQ(state(10.0, 6.47), CellState::kOccupied);
  EXPECT_EQ(state(11.0, 6.47), CellState::kOccupied);
  EXPECT_EQ(state(10.1, 6.47), CellState::kFree);
  EXPECT_EQ(state(10.9, 6.47), CellState::kFree);
  // ... and after inflation by 0.30 m a band of about 0.3 m stays open (x 10.35..10.65).
  EXPECT_TRUE(cs.segmentFree({10.4, 6.47}, {10.6, 6.47}));
  // The lap's four corridor centre lines, past the cabinet and the bench.
  EXPECT_TRUE(cs.segmentFree({5.5, 5.5}, {34.5, 5.5}));
  EXPECT_TRUE(cs.segmentFree({34.5, 5.5}, {34.5, 19.5}));
  EXPECT_TRUE(cs.segmentFree({34.5, 19.5}, {5.5, 19.5}));
  EXPECT_TRUE(cs.segmentFree({5.5, 19.5}, {5.5, 5.5}));
}

TEST(CorridorTestMap, IsOneStraightCorridor) {
  const ConfigSpace cs(loadMap(kMaps + "corridor_test.yaml"), ConfigSpaceParams{});
  EXPECT_EQ(cs.grid().width(), 400);
  EXPECT_EQ(cs.grid().height(), 80);
  const auto wps = readMission(kMaps + "corridor_test_mission.txt");
  ASSERT_EQ(wps.size(), 2u);
  EXPECT_TRUE(cs.segmentFree(wps[0], wps[1]));
  EXPECT_NEAR(cs.clearanceAt({10.0, 2.0}), 0.9, 0.05);  // half the 1.8 m width
  EXPECT_FALSE(cs.isFreeAt({10.0, 1.3}));               // within 0.30 m of the wall
}

}  // namespace
}  // namespace p3dx::map
