// p3plan against hostile options and files: options range-checked against the P3-DX, waypoint
// files bounded and checked, outputs that cannot be written are errors that never leave half a
// file (docs/robustness.md). Each case ran for seconds, died of bad_alloc, or exited 0 before.

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

const std::string kBinary = P3DX_BINARY_DIR "/apps/p3plan/p3plan";
const std::string kMaps = P3DX_SOURCE_DIR "/maps/";
const std::string kMap = kMaps + "corridor_test.yaml";
const std::string kMission = kMaps + "corridor_test_mission.txt";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class P3planLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "p3plan_limits_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/";
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::string file(const std::string& name, const std::string& content) const {
    std::ofstream(dir_ + name, std::ios::binary) << content;
    return dir_ + name;
  }
  // Killed after 30 s: a hang is a failure, not a stuck test.
  int run(const std::string& args, std::string* err = nullptr) const {
    const std::string e = dir_ + "stderr.txt";
    const int s = std::system(
        ("timeout -s KILL 30 " + kBinary + " " + args + " > /dev/null 2> '" + e + "'").c_str());
    if (err != nullptr) *err = slurp(e);
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  }
  // One line naming the program and every key; exit 2 for an option, 1 for a file
  // (docs/mission.md).
  void expectRefused(const std::string& args, const std::vector<std::string>& keys,
                     int status = 2) const {
    std::string err;
    EXPECT_EQ(run(args, &err), status) << args << "\n" << err;
    EXPECT_EQ(err.rfind("p3plan: ", 0), 0u) << err;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << err;
    for (const auto& k : keys) EXPECT_NE(err.find(k), std::string::npos) << k << " in " << err;
  }
  std::string dir_;
};

TEST_F(P3planLimits, OptionsAreRangeCheckedAgainstTheRobot) {
  const std::string base = kMap + " " + kMission + " -q ";
  expectRefused(base + "--dt 1e-6", {"--dt", "[0.001, 1]", "1e-6"});
  expectRefused(base + "--dt 1e9", {"--dt", "1e9"});
  expectRefused(base + "--speed 1e-9", {"--speed", "[0.01, 2.2]"});
  expectRefused(base + "--speed 1e308", {"--speed", "[0.01, 2.2]"});
  expectRefused(base + "--speed 2.95", {"--speed"});
  expectRefused(base + "--max-accel 1e-12", {"--max-accel", "[0.01, 10]"});
  expectRefused(base + "--max-omega 1e-12", {"--max-omega", "[0.01, 8.72"});
  expectRefused(base + "--margin 1e9", {"--margin", "[0, 2]"});
  expectRefused(base + "--time-limit 1e9", {"--time-limit", "600"});
  expectRefused(base + "--min-cell 100000", {"--min-cell"});
}

TEST_F(P3planLimits, TheSpeedLimitOfTheRobotIsAccepted) {
  EXPECT_EQ(run(kMap + " " + kMission + " -q --speed 2.2 --max-accel 1"), 0);
}

TEST_F(P3planLimits, RepeatedWaypointsAreNamedByLine) {
  const std::string wps = file("wps.txt", "# a mission\n1.0 1.0\n\n1.0 1.0\n4.0 1.0\n");
  expectRefused(kMap + " " + wps, {"wps.txt:4", "(1.00, 1.00)", "line 2"}, 1);
}

TEST_F(P3planLimits, WaypointFilesAreBounded) {
  std::string many;
  for (int i = 0; i < 1001; ++i) many += std::to_string(i % 2) + " " + std::to_string(i) + "\n";
  expectRefused(kMap + " " + file("many.txt", many), {"many.txt:1001", "1000 waypoints"}, 1);
  expectRefused(kMap + " " + file("big.txt", "# " + std::string(2u << 20, 'x') + "\n"),
                {"big.txt", "larger than the limit of 1048576 bytes"}, 1);
  expectRefused(kMap + " /dev/zero", {"/dev/zero: is a character device"}, 1);
  const std::string fifo = dir_ + "fifo.txt";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectRefused(kMap + " " + fifo, {"fifo.txt: is a FIFO"}, 1);
  expectRefused(fifo + " " + kMission, {"fifo.txt: is a FIFO"}, 1);
}

// -o /dev/full, --render /dev/full and a full stdout exited 0.
TEST_F(P3planLimits, UnwritableOutputsAreErrors) {
  std::string err;
  EXPECT_EQ(run(kMap + " " + kMission + " -q -o /dev/full", &err), 1);
  EXPECT_NE(err.find("/dev/full: write failed: No space left on device"), std::string::npos) << err;
  EXPECT_EQ(run(kMap + " " + kMission + " -q --render /dev/full -o " + dir_ + "t.csv", &err), 1);
  EXPECT_NE(err.find("/dev/full: write failed: No space left on device"), std::string::npos) << err;
  const int s = std::system(("timeout -s KILL 30 " + kBinary + " " + kMap + " " + kMission +
                             " -q > /dev/full 2> " + dir_ + "e.txt")
                                .c_str());
  EXPECT_EQ(WEXITSTATUS(s), 1);
  EXPECT_NE(slurp(dir_ + "e.txt").find("stdout: No space left on device"), std::string::npos);
}

TEST_F(P3planLimits, AFailedPlanNeverReplacesAGoodCsv) {
  const std::string csv = file("t.csv", "the good one\n");
  EXPECT_NE(run(kMap + " " + file("bad.txt", "1 1\nx y\n") + " -q -o " + csv), 0);
  EXPECT_EQ(slurp(csv), "the good one\n");
  EXPECT_EQ(run(kMap + " " + kMission + " -q -o " + csv), 0);
  EXPECT_EQ(slurp(csv).rfind("t,x,y,theta", 0), 0u);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 3u);  // t.csv, bad.txt, stderr.txt: no temporary left
}

}  // namespace
