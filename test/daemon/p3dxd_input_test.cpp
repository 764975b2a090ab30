// p3dxd against hostile files and full disks: a device, FIFO, oversized or multi-document
// config is refused with one line naming the program and the file, exit 2, without blocking;
// a summary or a record that cannot be written is an error and a non-zero exit
// (docs/robustness.md).
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace {

const std::string kSource = P3DX_SOURCE_DIR;
const std::string kBinary = std::string(P3DX_BINARY_DIR) + "/apps/p3dxd/p3dxd";

struct Result {
  int status = -1;
  std::string output;  // stdout + stderr
};

// `timeout` turns a program blocked on open into status 124 instead of a hung test.
Result run(const std::string& args) {
  Result r;
  const std::string cmd = "timeout -s KILL 20 " + kBinary + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

class P3dxdInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TempDir() + "/p3dxd_input_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/";
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ + name, std::ios::binary) << text;
    return dir_ + name;
  }
  std::string config(const std::string& extra = "") const {
    return write("p3dx.yaml", "map: " + kSource + "/maps/corridor_test.yaml\n" +
                                  "waypoints: " + kSource + "/maps/corridor_test_mission.txt\n" +
                                  "telemetry: {enabled: false}\n" + extra);
  }
  std::string fifo(const std::string& name) const {
    const std::string p = dir_ + name;
    EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
    return p;
  }
  std::string dir_;
};

// One line, naming the program.
void expectOneLine(const Result& r, const std::string& expected) {
  EXPECT_NE(r.output.find("p3dxd: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
}

// It read /dev/zero without bound and aborted on std::bad_alloc.
TEST_F(P3dxdInput, ADeviceAsConfigIsAClearError) {
  const Result r = run("--config /dev/zero");
  EXPECT_EQ(r.status, 2);
  expectOneLine(r, "/dev/zero: is a character device, not a regular file");
}

TEST_F(P3dxdInput, AFifoAsConfigIsRefusedWithoutBlocking) {
  const Result r = run("--config " + fifo("p3dx.yaml"));
  EXPECT_EQ(r.status, 2);
  expectOneLine(r, "p3dx.yaml: is a FIFO, not a regular file");
}

TEST_F(P3dxdInput, AFifoOrDeviceAsMapOrWaypointsIsRefused) {
  const std::string c = config();
  Result r = run("--config " + c + " --map " + fifo("map.yaml"));
  EXPECT_EQ(r.status, 2);
  expectOneLine(r, "map.yaml");
  r = run("--config " + c + " --waypoints /dev/zero");
  EXPECT_EQ(r.status, 2);
  expectOneLine(r, "/dev/zero");
}

TEST_F(P3dxdInput, AnOversizedConfigIsRefused) {
  const Result r = run("--config " + config("# " + std::string(2u << 20, 'x') + "\n"));
  EXPECT_EQ(r.status, 2);
  expectOneLine(r, "larger than the limit of 1048576 bytes");
}

// yaml-cpp's Load silently dropped everything after the first document.
TEST_F(P3dxdInput, ASecondYamlDocumentIsRefused) {
  const Result r = run("--config " + config("---\ncontrol: {rate_hz: 500}\n"));
  EXPECT_EQ(r.status, 2);
  expectOneLine(r, "a second YAML document at line 4");
}

// A config of one ',' made yaml-cpp's LoadAll spin, growing without bound (found by fuzzing).
TEST_F(P3dxdInput, AStrayCommaIsASyntaxErrorNotAHang) {
  const Result r = run("--config " + write("comma.yaml", ",\n"));
  EXPECT_EQ(r.status, 2) << r.output;
  expectOneLine(r, "YAML syntax error at line 1: unexpected ','");
}

// `--summary /dev/full` and `--record /dev/full` exited 0.
TEST_F(P3dxdInput, AnUnwritableSummaryOrRecordFailsTheRun) {
  const std::string c = config();
  Result r = run("--config " + c + " --fast --log-level off --summary /dev/full");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("p3dxd: --summary: /dev/full: write failed: No space left on device"),
            std::string::npos)
      << r.output;
  r = run("--config " + c + " --fast --log-level off --record /dev/full");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("p3dxd: --record: /dev/full: write failed: No space left on device"),
            std::string::npos)
      << r.output;
}

// The good summary of an earlier run stays when the new one cannot be written.
TEST_F(P3dxdInput, ASummaryReplacesTheOldOneAndLeavesNoTemporary) {
  const std::string summary = write("summary.json", "{\"earlier\": true}\n");
  const Result r = run("--config " + config() + " --fast --log-level off --summary " + summary +
                       " --record " + dir_ + "run.lcmlog");
  EXPECT_EQ(r.status, 0) << r.output;
  std::ifstream in(summary);
  std::stringstream json;
  json << in.rdbuf();
  EXPECT_NE(json.str().find("\"outcome\": \"goal_reached\""), std::string::npos) << json.str();
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 3u);  // p3dx.yaml, summary.json, run.lcmlog: no temporary left behind
}

}  // namespace
