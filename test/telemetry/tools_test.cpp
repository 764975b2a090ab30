// p3spy and p3report as a user runs them, on good, truncated, corrupt and foreign logs.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "tool_runner.hpp"

namespace p3dx::telemetry::test {
namespace {

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

bool isPng(const std::filesystem::path& path) {
  const auto bytes = readBytes(path.string());
  return bytes.size() > 2000 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' &&
         bytes[3] == 'G';
}

std::size_t countLines(const std::string& text, const std::string& prefix) {
  std::size_t n = 0, pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end == std::string::npos ? end : end - pos);
    if (line.rfind(prefix, 0) == 0) ++n;
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return n;
}

class ToolsTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    good_ = tempPath("good.lcmlog");
    const ToolResult r = runTool(kFakeRun + " --record " + good_ + " --cycles 200");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { std::remove(good_.c_str()); }
  static std::string good_;
};
std::string ToolsTest::good_;

TEST_F(ToolsTest, RobotSelectsOneRobotsChannels) {
  ToolResult r = runTool(kP3spy + " --robot p3dx --log " + good_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("P3DX_STATE"), std::string::npos) << r.out;
  r = runTool(kP3spy + " --robot alpha --log " + good_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("P3DX_STATE"), std::string::npos) << r.out;  // another robot's
  EXPECT_EQ(runTool(kP3spy + " --robot Alpha --log " + good_).status, 2);
  const std::string out = tempPath("robot_figures");
  r = runTool(kP3report + " --robot alpha " + good_ + " --out " + out);
  EXPECT_EQ(r.status, 1) << r.out << r.err;  // nothing of alpha's to plot
}

TEST_F(ToolsTest, SpyListsEveryChannelWithTypeCountAndRate) {
  const ToolResult r = runTool(kP3spy + " --log " + good_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("P3DX_STATE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("p3dx.state_t"), std::string::npos);
  EXPECT_NE(r.out.find("p3dx.sonar_t"), std::string::npos);
  EXPECT_NE(r.out.find("p3dx.plan_t"), std::string::npos);
  EXPECT_NE(r.out.find("p3dx.status_t"), std::string::npos);
  // 200 states at 10 Hz of simulated time (the log is stamped with the messages' utime).
  EXPECT_NE(r.out.find("200      10.00"), std::string::npos) << r.out;
  // The latest decoded fields of the selected channel (P3DX_STATE by default).
  EXPECT_NE(r.out.find("ref_index"), std::string::npos);
  EXPECT_NE(r.out.find("199"), std::string::npos);
}

TEST_F(ToolsTest, SpyFollowPrintsOneJsonLinePerMessage) {
  const ToolResult r = runTool(kP3spy + " --follow P3DX_STATE --log " + good_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(countLines(r.out, "{\"channel\":\"P3DX_STATE\",\"timestamp_us\":"), 200u);
  EXPECT_EQ(countLines(r.out, ""), 200u);
  EXPECT_NE(r.out.find("\"type\":\"p3dx.state_t\",\"msg\":{\"utime\":19900000,"),
            std::string::npos);
  const ToolResult status = runTool(kP3spy + " --follow 'P3DX_STAT.*' --log " + good_);
  EXPECT_EQ(countLines(status.out, "{\"channel\":\"P3DX_STATUS\""), 21u);
  EXPECT_NE(status.out.find("\"mode_name\":\"done\""), std::string::npos);
}

TEST_F(ToolsTest, SpyListsForeignChannelsWithoutFailing) {
  const std::string path = tempPath("foreign.lcmlog");
  {
    LogWriter writer(path);
    const std::uint8_t foreign[12] = {0xde, 0xad, 0xbe, 0xef, 1, 2, 3, 4, 5, 6, 7, 8};
    ASSERT_TRUE(writer.write(1, "SOMEONE_ELSE", foreign, sizeof(foreign)));
    const auto state = encode(p3dx::state_t{});
    ASSERT_TRUE(writer.write(2, "P3DX_STATE", state.data(), state.size()));
    // Our fingerprint, but cut short: listed as bad, not fatal.
    ASSERT_TRUE(writer.write(3, "P3DX_BROKEN", state.data(), 20));
  }
  const ToolResult r = runTool(kP3spy + " --log " + path + " --channel SOMEONE_ELSE");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("SOMEONE_ELSE"), std::string::npos);
  EXPECT_NE(r.out.find("foreign 0xdeadbeef01020304"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("p3dx.state_t (bad)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a p3dx type"), std::string::npos) << r.out;
  const ToolResult f = runTool(kP3spy + " --follow '.*' --log " + path);
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_NE(f.out.find("\"type\":null,\"fingerprint\":\"0xdeadbeef01020304\""), std::string::npos)
      << f.out;
  EXPECT_NE(f.out.find("\"error\":\"does not decode\""), std::string::npos) << f.out;
  std::remove(path.c_str());
}

TEST_F(ToolsTest, SpyOnATruncatedLogReportsItAndExitsNonZero) {
  const std::string path = tempPath("truncated.lcmlog");
  auto bytes = readBytes(good_);
  bytes.resize(bytes.size() / 2);
  writeBytes(path, bytes);
  const ToolResult r = runTool(kP3spy + " --log " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("P3DX_STATE"), std::string::npos);  // what was read is still shown
  std::remove(path.c_str());
}

TEST_F(ToolsTest, SpyOnACorruptLogReportsItAndExitsNonZero) {
  const std::string path = tempPath("corrupt.lcmlog");
  auto bytes = readBytes(good_);
  std::int64_t offset = 0;
  {
    LogReader reader(good_);  // find the header of the 100th event
    LogEvent e;
    for (int i = 0; i < 100; ++i) ASSERT_EQ(reader.next(e), LogStatus::kOk);
    offset = reader.offset();
  }
  for (std::size_t i = 0; i < 16; ++i) bytes[static_cast<std::size_t>(offset) + i] = 0x5A;
  writeBytes(path, bytes);
  const ToolResult r = runTool(kP3spy + " --log " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("corrupt: bad sync word 0x5A5A5A5A at byte " + std::to_string(offset)),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("P3DX_STATE"), std::string::npos);  // the 100 events before are shown
  const std::string text = tempPath("text.txt");
  {
    std::ofstream out(text);
    for (int i = 0; i < 20; ++i) out << "this is not an LCM log\n";
  }
  const ToolResult garbage_follow = runTool(kP3spy + " --follow '.*' --log " + text);
  std::remove(text.c_str());
  EXPECT_EQ(garbage_follow.status, 2);
  EXPECT_NE(garbage_follow.err.find("not an LCM log"), std::string::npos) << garbage_follow.err;
  std::remove(path.c_str());
}

TEST_F(ToolsTest, ABadFollowRegexIsAUsageError) {
  // Before: exit 1, the status of a file that cannot be opened; every other usage error is 2.
  const ToolResult r = runTool(kP3spy + " --log " + good_ + " --follow '('");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.rfind("p3spy: --follow: ", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(ToolsTest, SpyOnAMissingLogNamesIt) {
  const ToolResult r = runTool(kP3spy + " --log /nonexistent/run.lcmlog");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("/nonexistent/run.lcmlog"), std::string::npos) << r.err;
}

TEST_F(ToolsTest, ReportWritesEveryFigure) {
  const std::string out = tempPath("report");
  const ToolResult r =
      runTool(kP3report + " " + good_ + " --out " + out + " --map maps/corridor_test.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"map.png", "omega.png", "v.png", "sonar.png", "cross_track.png"}) {
    EXPECT_TRUE(isPng(std::filesystem::path(out) / name)) << name;
  }
  EXPECT_NE(r.out.find("200 states, 200 sonar, 21 status, 1 plan"), std::string::npos) << r.out;
  std::filesystem::remove_all(out);
}

TEST_F(ToolsTest, ReportCallsTheMessagesItDoesNotDrawSoNotForeign) {
  // p3dxd's own P3DX_PARTICLES and P3DX_SIM_TRUTH were "2403 foreign" after every scripts/lap.
  const std::string path = tempPath("not_drawn.lcmlog");
  {
    LogWriter writer(path);
    const auto state = encode(p3dx::state_t{});
    ASSERT_TRUE(writer.write(1, "P3DX_STATE", state.data(), state.size()));
    const auto truth = encode(p3dx::sim_truth_t{});
    ASSERT_TRUE(writer.write(2, "P3DX_SIM_TRUTH", truth.data(), truth.size()));
    const std::uint8_t foreign[12] = {0xde, 0xad, 0xbe, 0xef, 1, 2, 3, 4, 5, 6, 7, 8};
    ASSERT_TRUE(writer.write(3, "SOMEONE_ELSE", foreign, sizeof(foreign)));
  }
  const std::string out = tempPath("report_not_drawn");
  const ToolResult r = runTool(kP3report + " " + path + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1 states, 0 sonar, 0 status, 0 plan, 2 not drawn"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("foreign"), std::string::npos) << r.out;
  std::filesystem::remove_all(out);
  std::remove(path.c_str());
}

TEST_F(ToolsTest, ReportOnATruncatedLogDrawsWhatWasReadAndExitsNonZero) {
  const std::string path = tempPath("truncated_report.lcmlog");
  auto bytes = readBytes(good_);
  bytes.resize(bytes.size() - 5);
  writeBytes(path, bytes);
  const std::string out = tempPath("report_truncated");
  const ToolResult r = runTool(kP3report + " " + path + " --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_TRUE(isPng(std::filesystem::path(out) / "map.png"));
  std::filesystem::remove_all(out);
  std::remove(path.c_str());
}

TEST_F(ToolsTest, ReportOnACorruptLogExitsNonZeroWithAClearMessage) {
  const std::string path = tempPath("corrupt_report.lcmlog");
  auto bytes = readBytes(good_);
  bytes[1] ^= 0xFF;  // the first sync word
  writeBytes(path, bytes);
  const std::string out = tempPath("report_corrupt");
  const ToolResult r = runTool(kP3report + " " + path + " --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("corrupt: bad sync word"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing to plot"), std::string::npos) << r.err;
  std::filesystem::remove_all(out);
  std::remove(path.c_str());
}

TEST_F(ToolsTest, ReportWithoutStatesOrWithABadMapFails) {
  const std::string path = tempPath("empty.lcmlog");
  { LogWriter writer(path); }
  const std::string out = tempPath("report_empty");
  const ToolResult r = runTool(kP3report + " " + path + " --out " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no P3DX_STATE"), std::string::npos) << r.err;
  const ToolResult m =
      runTool(kP3report + " " + good_ + " --out " + out + " --map /nonexistent.yaml");
  EXPECT_EQ(m.status, 1);
  EXPECT_NE(m.err.find("/nonexistent.yaml"), std::string::npos) << m.err;
  std::filesystem::remove_all(out);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace p3dx::telemetry::test
