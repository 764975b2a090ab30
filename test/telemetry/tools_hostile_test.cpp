// p3spy and p3report on hostile logs and outputs: a channel name with terminal escapes, a state
// with an absurd utime, messages with bad array lengths, a full stdout (docs/robustness.md).
#include <sys/stat.h>

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "tool_runner.hpp"

namespace p3dx::telemetry {
namespace {

using test::kP3report;
using test::kP3spy;
using test::runTool;
using test::tempPath;

// A short run: 40 states 0.1 s apart, with a plan.
void writeRun(LogWriter& writer, std::int64_t odd_utime = 0) {
  p3dx::plan_t plan{};
  plan.n = 2;
  plan.t = {0.0, 1.0};
  plan.x = {0.0, 1.0};
  plan.y = {0.0, 0.0};
  plan.theta = {0.0, 0.0};
  plan.v = {0.0, 0.0};
  plan.omega = {0.0, 0.0};
  plan.s = {0.0, 1.0};
  plan.n_waypoints = 0;
  const auto p = encode(plan);
  ASSERT_TRUE(writer.write(1, kPlanChannel, p.data(), p.size()));
  for (int i = 0; i < 40; ++i) {
    p3dx::state_t s{};
    s.utime = 1'000'000 + i * 100'000;
    if (i == 20 && odd_utime != 0) s.utime = odd_utime;
    s.odom_x = 0.025 * i;
    s.v_ref = 0.25;
    const auto bytes = encode(s);
    ASSERT_TRUE(writer.write(s.utime, kStateChannel, bytes.data(), bytes.size()));
  }
}

TEST(ToolsHostile, ChannelNamesAreSanitizedBeforePrinting) {
  const std::string path = tempPath("escape.lcmlog");
  {
    LogWriter writer(path);
    const auto s = encode(p3dx::state_t{});
    ASSERT_TRUE(writer.write(1, "EVIL\x1b[2J\x07", s.data(), s.size()));
  }
  const auto r = runTool(kP3spy + " --log " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\x07'), std::string::npos);
  EXPECT_NE(r.out.find("EVIL\\x1b[2J\\x07"), std::string::npos) << r.out;
  // JSON lines escape it too.
  const auto f = runTool(kP3spy + " --log " + path + " --follow 'EVIL.*'");
  EXPECT_EQ(f.out.find('\x1b'), std::string::npos) << f.out;
}

// The dashed-line loop ran to the last time instead of the panel: 10^13 px of dashes.
TEST(ToolsHostile, ReportEndsOnAHugeUtime) {
  const std::string path = tempPath("huge_utime.lcmlog");
  {
    LogWriter writer(path);
    writeRun(writer, std::int64_t{4'000'000'000'000'000'000});
  }
  const std::string out = tempPath("huge_utime_figs");
  const auto r = runTool("timeout -s KILL 60 " + kP3report + " " + path + " --out " + out);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("40 states"), std::string::npos) << r.out;
}

// plan_t n = 2^31 - 1, a negative n, a negative string length: the whole log was dropped.
TEST(ToolsHostile, MalformedMessagesAreSkippedAndNamed) {
  const std::string path = tempPath("bad_lengths.lcmlog");
  {
    LogWriter writer(path);
    writeRun(writer);
    p3dx::plan_t plan{};
    std::vector<std::uint8_t> bad = encode(plan);
    for (const std::uint32_t n : {0x7fffffffu, 0xffffffffu}) {
      for (int i = 0; i < 4; ++i) bad[16 + i] = static_cast<std::uint8_t>(n >> (24 - 8 * i));
      ASSERT_TRUE(writer.write(9, kPlanChannel, bad.data(), bad.size()));
    }
    p3dx::status_t status{};
    status.fault = "x";
    std::vector<std::uint8_t> st = encode(status);
    ASSERT_TRUE(writer.write(10, kStatusChannel, st.data(), st.size()));
  }
  const std::string out = tempPath("bad_lengths_figs");
  const auto r = runTool("timeout -s KILL 60 " + kP3report + " " + path + " --out " + out);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("40 states"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 malformed (skipped)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("event 41 on P3DX_PLAN is not a valid plan_t"), std::string::npos) << r.err;
  const auto spy = runTool(kP3spy + " --log " + path);
  EXPECT_EQ(spy.status, 0) << spy.err;
  EXPECT_NE(spy.out.find("p3dx.plan_t (bad)"), std::string::npos) << spy.out;
}

// `p3spy --follow > /dev/full` exited 0.
TEST(ToolsHostile, AFullStdoutIsAnError) {
  const std::string path = tempPath("full.lcmlog");
  {
    LogWriter writer(path);
    writeRun(writer);
  }
  auto r = runTool(kP3spy + " --log " + path + " --follow '.*' > /dev/full");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("p3spy: cannot write to stdout: No space left on device"), std::string::npos)
      << r.err;
  r = runTool(kP3spy + " --log " + path + " > /dev/full");
  EXPECT_EQ(r.status, 1);
}

TEST(ToolsHostile, AFifoIsRefusedWithoutBlocking) {
  const std::string fifo = tempPath("fifo.lcmlog");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto r = runTool("timeout -s KILL 20 " + kP3spy + " --log " + fifo);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("is a FIFO, not a regular file"), std::string::npos) << r.err;
  r = runTool("timeout -s KILL 20 " + kP3report + " " + fifo + " --out " + tempPath("f"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("is a FIFO"), std::string::npos) << r.err;
  const std::string good = tempPath("good.lcmlog");
  {
    LogWriter writer(good);
    writeRun(writer);
  }
  r = runTool("timeout -s KILL 20 " + kP3report + " " + good + " --map " + fifo + " --out " +
              tempPath("g"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("is a FIFO"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace p3dx::telemetry
