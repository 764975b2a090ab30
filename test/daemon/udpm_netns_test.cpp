// The daemon on the real LCM transport, several processes: inside a private network namespace
// (nothing can leave it) p3dxd publishes on udpm://, lcm-logger records, then p3spy --log and
// p3report read the recording. Skipped when network namespaces are not permitted.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/subprocess.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kBin = P3DX_BINARY_DIR "/apps";
const std::string kSrc = P3DX_SOURCE_DIR;

using p3dx::test_support::readText;

// Runs a shell command; returns its exit status, stdout+stderr in `out`.
int run(const std::string& command, std::string& out) {
  const p3dx::test_support::CommandResult r = p3dx::test_support::runMerged(command);
  out = r.out;
  return r.status;
}

TEST(DaemonUdpm, PublishesALapThatLcmLoggerRecordsAndTheToolsRead) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("p3dx_daemon_udpm_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::string out;
  if (run("unshare -n true", out) != 0) {
    GTEST_SKIP() << "unshare -n is not permitted here; this test never publishes on udpm "
                    "outside a private network namespace";
  }
  if (run("command -v ip && command -v lcm-logger", out) != 0) {
    GTEST_SKIP() << "ip (iproute2) or lcm-logger (liblcm-bin) is not installed";
  }
  const std::string url = "udpm://239.255.76.67:7667?ttl=0";
  {
    std::ofstream c(dir / "corridor.yaml");
    c << "map: " << kSrc << "/maps/corridor_test.yaml\n"
      << "waypoints: " << kSrc << "/maps/corridor_test_mission.txt\n"
      << "driver: sim\nsim: {realtime: false, seed: 3}\n"
      << "telemetry: {enabled: true, lcm_url: \"" << url << "\", queue_size: 100000}\n";
  }
  const std::string log = (dir / "run.lcmlog").string();
  {
    std::ofstream s(dir / "run.sh");
    // set -e: if the namespace's loopback cannot carry multicast, nothing is published.
    s << "set -e\nip link set lo up\nip link set lo multicast on\n"
         "ip route add 224.0.0.0/4 dev lo\n"
      << "lcm-logger -q -f --lcm-url='" << url << "' '" << log << "' & LOGGER=$!\n"
      << "i=0; while [ ! -e '" << log << "' ] && [ $i -lt 200 ]; do sleep 0.05; i=$((i+1)); done\n"
      << "sleep 0.3\n"
      << "'" << kBin << "/p3dxd/p3dxd' --config '" << (dir / "corridor.yaml").string()
      << "' --summary '" << (dir / "summary.json").string() << "'; echo daemon=$?\n"
      << "sleep 0.5\nkill -INT $LOGGER\nwait $LOGGER || true\n";
  }
  ASSERT_EQ(run("unshare -n sh '" + (dir / "run.sh").string() + "'", out), 0) << out;
  EXPECT_NE(out.find("daemon=0"), std::string::npos) << out;
  EXPECT_NE(readText((dir / "summary.json").string()).find("\"goal_reached\": true"),
            std::string::npos);

  // The recording, read by the tools: every daemon channel with our types, and a plan.
  ASSERT_EQ(run("'" + kBin + "/p3spy/p3spy' --log '" + log + "'", out), 0) << out;
  for (const char* expected : {"P3DX_STATE", "p3dx.state_t", "P3DX_SONAR", "p3dx.sonar_t",
                               "P3DX_PLAN", "p3dx.plan_t", "P3DX_STATUS", "p3dx.status_t"}) {
    EXPECT_NE(out.find(expected), std::string::npos) << expected << " missing in\n" << out;
  }
  ASSERT_EQ(run("'" + kBin + "/p3report/p3report' '" + log + "' --out '" +
                    (dir / "report").string() + "' --map '" + kSrc + "/maps/corridor_test.yaml'",
                out),
            0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "report" / "map.png"));
  EXPECT_TRUE(fs::exists(dir / "report" / "cross_track.png"));
  fs::remove_all(dir);
}

}  // namespace
