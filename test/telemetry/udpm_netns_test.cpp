// The real transport, several processes: inside a private network namespace (nothing can leave
// it), a publisher sends on udpm://, lcm-logger records, p3spy watches live; then p3spy --log and
// p3report read the recording. Skipped when unprivileged namespaces are not permitted.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "tool_runner.hpp"

namespace p3dx::telemetry::test {
namespace {

TEST(UdpmNetns, PublisherLoggerSpyAndReportOverRealMulticast) {
  if (runTool("unshare -n true").status != 0) {
    GTEST_SKIP() << "unshare -n is not permitted here (needs root or user namespaces); the udpm "
                    "test never publishes outside a private network namespace";
  }
  if (runTool("command -v ip && command -v lcm-logger").status != 0) {
    GTEST_SKIP() << "ip (iproute2) or lcm-logger (liblcm-bin) is not installed";
  }
  const std::string dir = tempPath("netns");
  std::filesystem::create_directories(dir);
  const std::string log = dir + "/run.lcmlog";
  const std::string script = dir + "/run.sh";
  {
    std::ofstream s(script);
    // set -e: if the namespace's loopback cannot carry multicast, nothing is published.
    s << "set -e\n"
         "ip link set lo up\n"
         "ip link set lo multicast on\n"
         "ip route add 224.0.0.0/4 dev lo\n"
         "URL='udpm://239.255.76.67:7667?ttl=0'\n"
         "lcm-logger -q -f --lcm-url=\"$URL\" '"
      << log
      << "' & LOGGER=$!\n"
         "'"
      << kP3spy << "' --url \"$URL\" > '" << dir
      << "/live.txt' 2>&1 & SPY=$!\n"
         "'"
      << kP3spy << "' --url \"$URL\" --follow P3DX_STATUS > '" << dir
      << "/follow.txt' 2>&1 & FOLLOW=$!\n"
         "i=0; while [ ! -e '"
      << log
      << "' ] && [ $i -lt 200 ]; do sleep 0.05; i=$((i+1)); done\n"
         "sleep 0.5\n"
         "'"
      << kFakeRun
      << "' --url \"$URL\" --cycles 100 --rate 50 --realtime\n"
         "sleep 0.3\n"
         "kill -INT $SPY $FOLLOW $LOGGER\n"
         "wait $SPY; echo spy=$?\n"
         "wait $FOLLOW; echo follow=$?\n"
         "wait $LOGGER || true\n";
  }
  const ToolResult run = runTool("unshare -n sh '" + script + "'");
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("spy=0"), std::string::npos) << run.out;  // Ctrl-C: clean exit 0
  EXPECT_NE(run.out.find("follow=0"), std::string::npos) << run.out;

  // The live table saw our channels and types.
  const std::string live = readText(dir + "/live.txt");
  EXPECT_NE(live.find("P3DX_STATE"), std::string::npos) << live;
  EXPECT_NE(live.find("p3dx.state_t"), std::string::npos) << live;
  EXPECT_NE(live.find("p3dx.sonar_t"), std::string::npos) << live;
  const std::string follow = readText(dir + "/follow.txt");
  EXPECT_NE(follow.find("{\"channel\":\"P3DX_STATUS\""), std::string::npos) << follow;
  EXPECT_EQ(follow.find("P3DX_STATE\""), std::string::npos) << "follow printed other channels";

  // The recording holds the run.
  std::size_t states = 0, plans = 0;
  {
    LogReader reader(log);
    LogEvent e;
    LogStatus st;
    while ((st = reader.next(e)) == LogStatus::kOk) {
      p3dx::state_t s{};
      if (e.channel == kStateChannel && decode(e.data, s)) ++states;
      if (e.channel == kPlanChannel) ++plans;
    }
    EXPECT_EQ(st, LogStatus::kEnd) << reader.error();
  }
  EXPECT_GE(states, 50u);  // 100 sent on the loopback; a start-up race may cost the first few
  EXPECT_LE(states, 100u);
  EXPECT_GE(plans, 1u);

  const ToolResult spy = runTool(kP3spy + " --log '" + log + "'");
  ASSERT_EQ(spy.status, 0) << spy.err;
  EXPECT_NE(spy.out.find("p3dx.state_t"), std::string::npos) << spy.out;
  const ToolResult report = runTool(kP3report + " '" + log + "' --out '" + dir + "/report'");
  ASSERT_EQ(report.status, 0) << report.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/map.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/sonar.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace p3dx::telemetry::test
