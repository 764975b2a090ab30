// p3plan as a user runs it: success writes the CSV on stdout; every bad input gives one line on
// stderr naming the file, line or value, a non-zero exit status and nothing on stdout.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/trajectory/trajectory.hpp"
#include "support/subprocess.hpp"

namespace {

const std::string kBinary = P3DX_BINARY_DIR "/apps/p3plan/p3plan";
const std::string kMaps = P3DX_SOURCE_DIR "/maps/";

using CliRun = p3dx::test_support::CommandResult;
using p3dx::test_support::readText;

class P3planCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "p3plan_cli_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/";
    ASSERT_EQ(std::system(("mkdir -p '" + dir_ + "'").c_str()), 0);
  }

  std::string file(const std::string& name, const std::string& content) const {
    const std::string path = dir_ + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }

  // A 5 x 3 m room (0.05 m/px) with 2 px walls; `split` adds a wall across it at x = 2.5 m.
  std::string room(const std::string& name, bool split = false) const {
    const int w = 100;
    const int h = 60;
    std::string pgm = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const bool wall = r < 2 || c < 2 || r >= h - 2 || c >= w - 2 || (split && c / 2 == 25);
        pgm.push_back(static_cast<char>(wall ? 0 : 254));
      }
    }
    file(name + ".pgm", pgm);
    return file(name + ".yaml", "image: " + name +
                                    ".pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                                    "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  }

  CliRun run(const std::string& args) const {
    return p3dx::test_support::run(kBinary + " " + args);
  }

  // The bad-input contract: non-zero exit, nothing on stdout, one stderr line holding `key`.
  void expectOneLineError(const std::string& args, const std::vector<std::string>& keys) const {
    const CliRun r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_TRUE(r.out.empty()) << args << "\nstdout: " << r.out.substr(0, 200);
    ASSERT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    for (const std::string& k : keys) {
      EXPECT_NE(r.err.find(k), std::string::npos) << "'" << k << "' not in: " << r.err;
    }
  }

  std::string dir_;
};

TEST_F(P3planCli, PlansTheFifthFloorAndRenders) {
  const std::string png = dir_ + "plan.png";
  const CliRun r =
      run(kMaps + "fifth_floor.yaml " + kMaps + "fifth_floor_mission.txt --render " + png);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("t,x,y,theta,v,omega,curvature,s\n", 0), 0u);
  EXPECT_NE(r.err.find("leaves"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("min clearance"), std::string::npos) << r.err;
  const std::string bytes = readText(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  // stdout is a valid trajectory file.
  const p3dx::trajectory::Trajectory traj = p3dx::trajectory::readCsv(file("traj.csv", r.out));
  EXPECT_GT(traj.size(), 100u);
}

// The render is always a PNG: another extension is a usage error, refused before any planning.
TEST_F(P3planCli, ARenderNotNamedPngIsAUsageError) {
  const std::string jpg = dir_ + "plan.jpg";
  std::remove(jpg.c_str());
  const CliRun r =
      run(kMaps + "fifth_floor.yaml " + kMaps + "fifth_floor_mission.txt --render " + jpg);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("ends in .jpg, but a PNG is written"), std::string::npos) << r.err;
  EXPECT_TRUE(readText(jpg).empty()) << "written anyway";
  EXPECT_EQ(run(kMaps + "fifth_floor.yaml " + kMaps + "fifth_floor_mission.txt -q -o " + dir_ +
                "t.csv --render " + dir_ + "PLAN.PNG")
                .status,
            0);
}

TEST_F(P3planCli, QuietAndOutputFile) {
  const std::string map = room("room");
  const std::string wps = file("wps.txt", "0.6 0.6\n4.4 2.4\n");
  const std::string csv = dir_ + "out.csv";
  const CliRun r =
      run(map + " " + wps + " --quiet --interp spline --speed 0.5 --min-cell-m 0.2 -o " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(r.err.empty()) << r.err;
  const p3dx::trajectory::Trajectory traj = p3dx::trajectory::readCsv(csv);
  double vmax = 0.0;
  for (const auto& s : traj) vmax = std::max(vmax, s.v);
  EXPECT_NEAR(vmax, 0.5, 1e-6);
}

TEST_F(P3planCli, BareImageUsesTheResolutionOption) {
  room("room");
  const std::string bare = dir_ + "bare.pgm";
  ASSERT_EQ(std::rename((dir_ + "room.pgm").c_str(), bare.c_str()), 0);
  // 100 x 60 px at 0.1 m/px is 10 x 6 m: (9, 5) is inside only at that resolution.
  const std::string wps = file("wps.txt", "1 1\n9 5\n");
  const CliRun r = run(bare + " " + wps + " --quiet --resolution 0.1");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto traj = p3dx::trajectory::readCsv(file("bare.csv", r.out));
  EXPECT_NEAR(traj.back().x, 9.0, 1e-6);
  expectOneLineError(bare + " " + wps, {"waypoint 2 (9.00, 5.00)", "outside the map"});
}

TEST_F(P3planCli, EveryPlannerRunsFromTheCommandLine) {
  const std::string map = room("room");
  const std::string wps = file("wps.txt", "0.6 0.6\n4.4 2.4\n0.6 2.4\n");
  for (const std::string p : {"quadtree", "rrtstar", "prm", "bitstar"}) {
    const CliRun r = run(map + " " + wps + " --quiet --time-limit 0.1 --seed 3 --planner " + p);
    EXPECT_EQ(r.status, 0) << p << ": " << r.err;
    EXPECT_EQ(r.out.rfind("t,x,y,theta,v,omega", 0), 0u) << p;
  }
}

TEST_F(P3planCli, MapErrors) {
  const std::string wps = file("wps.txt", "0.6 0.6\n4.4 2.4\n");
  expectOneLineError(dir_ + "missing.yaml " + wps, {"missing.yaml"});
  expectOneLineError(file("garbage.pgm", "hello, I am not an image\n") + " " + wps,
                     {"garbage.pgm"});
  std::string trunc = "P5\n100 60\n255\n" + std::string(500, '\xfe');
  expectOneLineError(file("trunc.pgm", trunc) + " " + wps, {"trunc.pgm"});
  expectOneLineError(file("huge.pgm", "P5\n50000 40000\n255\n" + std::string(64, '\0')) + " " + wps,
                     {"huge.pgm", "50000"});
  room("room");
  expectOneLineError(file("nores.yaml",
                          "image: room.pgm\norigin: [0, 0, 0]\nnegate: 0\n"
                          "occupied_thresh: 0.65\nfree_thresh: 0.196\n") +
                         " " + wps,
                     {"nores.yaml", "resolution"});
  expectOneLineError(file("badres.yaml",
                          "image: room.pgm\nresolution: fast\norigin: [0, 0, 0]\n"
                          "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n") +
                         " " + wps,
                     {"badres.yaml", "resolution"});
}

TEST_F(P3planCli, WaypointErrors) {
  const std::string map = room("room");
  expectOneLineError(map + " " + dir_ + "none.txt", {"none.txt"});
  expectOneLineError(map + " " + file("outside.txt", "0.6 0.6\n7 1\n"),
                     {"outside.txt", "waypoint 2 (7.00, 1.00)", "outside the map"});
  expectOneLineError(
      map + " " + file("wall.txt", "0.05 1.5\n2 1.5\n"),
      {"wall.txt", "waypoint 1 (0.05, 1.50)", "inside an obstacle", "m from free space"});
  expectOneLineError(map + " " + file("close.txt", "0.6 0.6\n2 0.25\n"),
                     {"waypoint 2 (2.00, 0.25)", "m from free space"});
  expectOneLineError(map + " " + file("malformed.txt", "# two\n0.6 0.6\n1.0 abc\n2 2\n"),
                     {"malformed.txt:3:", "1.0 abc"});
  expectOneLineError(map + " " + file("one.txt", "0.6 0.6\n"), {"one.txt", "at least 2"});
  const std::string split = room("split", true);
  expectOneLineError(split + " " + file("apart.txt", "0.6 1.5\n1.0 1.5\n4 1.5\n"),
                     {"apart.txt", "no path for leg 2", "waypoint 3 (4.00, 1.50)"});
}

TEST_F(P3planCli, OptionErrors) {
  const std::string map = room("room");
  const std::string wps = file("wps.txt", "0.6 0.6\n4.4 2.4\n");
  expectOneLineError(map + " " + wps + " --speed -1", {"--speed", "-1"});
  expectOneLineError(map + " " + wps + " --planner astar", {"--planner", "astar"});
  expectOneLineError(map + " " + wps + " --min-cell 0", {"--min-cell"});
  expectOneLineError(map + " " + wps + " --min-cell-m 0.01", {"--min-cell-m", "0.01"});
  expectOneLineError(map + " " + wps + " --dt abc", {"--dt", "abc"});
  expectOneLineError(map, {"WAYPOINTS"});
}

}  // namespace
