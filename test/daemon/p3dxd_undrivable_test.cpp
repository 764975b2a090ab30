// p3dxd refuses what cannot be driven, before the robot moves: a trajectory CSV through a wall
// or outside the map, an initial pose outside the map or inside an obstacle (before, each was
// driven: `goal_reached`, exit 0, with collisions). The reason names the sample or the pose;
// a trajectory p3plan planned on the same map is still driven (docs/robustness.md).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "support/subprocess.hpp"
#include "support/temp_dir.hpp"

namespace p3dx {
namespace {

const std::string kSource = P3DX_SOURCE_DIR;
const std::string kP3dxd = std::string(P3DX_BINARY_DIR) + "/apps/p3dxd/p3dxd";
const std::string kP3plan = std::string(P3DX_BINARY_DIR) + "/apps/p3plan/p3plan";

class P3dxdUndrivable : public test::TempDirTest {
 protected:
  P3dxdUndrivable() : TempDirTest("p3dxd_undrivable_") {}

  // A 5 x 3 m map of two rooms, south and north of a 0.2 m wall along y = 1.5 m.
  std::string twoRooms() {
    const int w = 100, h = 60;  // 0.05 m/px
    std::string pgm = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
    for (int row = 0; row < h; ++row) {
      for (int col = 0; col < w; ++col) {
        const bool border = row == 0 || col == 0 || row == h - 1 || col == w - 1;
        const bool wall = row >= 28 && row < 32;
        pgm += static_cast<char>(border || wall ? 0 : 254);
      }
    }
    write("rooms.pgm", pgm);
    return write("rooms.yaml",
                 "image: rooms.pgm\nmode: trinary\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                 "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  }
  // The corridor map (20 x 4 m, one 1.8 m corridor along y = 2, unknown space round it) or
  // @p map, and a trajectory CSV.
  std::string config(const std::string& trajectory, const std::string& extra = "",
                     const std::string& map = kSource + "/maps/corridor_test.yaml") {
    return write("p3dx.yaml", "map: " + map + "\n" + "trajectory: " + trajectory + "\n" +
                                  "telemetry: {enabled: false}\n" + extra);
  }
  // A straight line from (x0, y0) to (x1, y1) at 0.3 m/s, one sample every 0.1 s.
  std::string line(double x0, double y0, double x1, double y1, int samples = 0) {
    const double length = std::hypot(x1 - x0, y1 - y0);
    const int n = samples > 0 ? samples : static_cast<int>(length / 0.03) + 1;
    std::string csv = "t,x,y,theta,v,omega\n";
    const double theta = std::atan2(y1 - y0, x1 - x0);
    for (int i = 0; i < n; ++i) {
      const double f = static_cast<double>(i) / (n - 1);
      csv += std::to_string(f * length / 0.3) + "," + std::to_string(x0 + f * (x1 - x0)) + "," +
             std::to_string(y0 + f * (y1 - y0)) + "," + std::to_string(theta) + ",0.3,0\n";
    }
    return write("line.csv", csv);
  }
  test_support::CommandResult drive(const std::string& config_path) {
    return test_support::run("timeout -s KILL 60 " + kP3dxd + " --config " + config_path +
                             " --fast --log-level off");
  }
};

// The refusal: exit 1, one line naming the program, the file and the reason; nothing driven
// (no run summary on stderr).
void expectRefused(const test_support::CommandResult& r, const std::string& reason) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err.rfind("p3dxd: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST_F(P3dxdUndrivable, ATrajectoryThroughAWallIsRefused) {
  // East along the south room, then one jump north through the wall into the north room: every
  // sample is free, the line between the last two is not.
  const std::string csv = write("wall.csv",
                                "t,x,y,theta,v,omega\n"
                                "0,1,0.75,0,0.3,0\n"
                                "10,4,0.75,0,0.3,0\n"
                                "15,4,2.25,1.57,0.3,0\n");
  const auto r = drive(config(csv, "", twoRooms()));
  expectRefused(r, "wall.csv: the line from sample 2 to 3 at (4.00, 1.");
  EXPECT_NE(r.err.find("refusing to drive it"), std::string::npos) << r.err;
}

TEST_F(P3dxdUndrivable, ATrajectoryOfDenseSamplesIntoAWallIsRefused) {
  expectRefused(drive(config(line(2, 2, 2, 0.5))), "is too close to an obstacle: clearance 0.");
  EXPECT_NE(drive(config(line(2, 2, 2, 0.5))).err.find("is less than the robot radius 0.25 m"),
            std::string::npos);
}

TEST_F(P3dxdUndrivable, ATrajectoryOutsideTheMapIsRefused) {
  expectRefused(drive(config(line(30, 2, 35, 2))),
                "sample 1 (t = 0.00 s) at (30.00, 2.00) is outside the map (x 0.00..20.00 m, "
                "y 0.00..4.00 m)");
}

TEST_F(P3dxdUndrivable, AnInitialPoseOutsideTheMapIsRefused) {
  expectRefused(drive(config(line(2, 2, 6, 2), "initial_pose: [-5, 2, 0]\n")),
                "the initial pose (-5.00, 2.00) is outside the map");
}

TEST_F(P3dxdUndrivable, AnInitialPoseInsideAWallIsRefused) {
  expectRefused(drive(config(line(1, 0.75, 4, 0.75), "initial_pose: [2, 1.5, 0]\n", twoRooms())),
                "the initial pose (2.00, 1.50) is inside an obstacle: clearance 0.00 m");
  expectRefused(drive(config(line(2, 2, 6, 2), "initial_pose: [3, 0.5, 0]\n")),
                "the initial pose (3.00, 0.50) is in unknown space");
}

TEST_F(P3dxdUndrivable, CheckRefusesItToo) {
  const auto r = test_support::run(kP3dxd + " --check --config " +
                                   config(line(2, 2, 6, 2), "initial_pose: [3, 0.5, 0]\n"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("the initial pose (3.00, 0.50) is in unknown space"), std::string::npos)
      << r.err;
}

TEST_F(P3dxdUndrivable, APlannedTrajectoryAndAFreeLineAreStillDriven) {
  const std::string planned = (dir_ / "planned.csv").string();
  ASSERT_EQ(test_support::run(kP3plan + " " + kSource + "/maps/corridor_test.yaml " + kSource +
                              "/maps/corridor_test_mission.txt -o " + planned)
                .status,
            0);
  auto r = drive(config(planned));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("goal_reached"), std::string::npos) << r.err;
  r = drive(config(line(2, 2, 6, 2)));
  EXPECT_EQ(r.status, 0) << r.err;
}

}  // namespace
}  // namespace p3dx
