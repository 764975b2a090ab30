// `p3dxd --fast --record FILE` stamps its events in simulated time, as README says: the log of
// a 60 s corridor run spans about 60 s at the loop's 10 Hz (it spanned the half second of wall
// time the run took, so p3spy --log showed P3DX_STATE at 6603 Hz); and utime, in us since the
// Unix epoch, starts at the run's start (docs/telemetry.md, "Time").
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "support/subprocess.hpp"
#include "support/temp_dir.hpp"

namespace p3dx {
namespace {

const std::string kSource = P3DX_SOURCE_DIR;
const std::string kP3dxd = std::string(P3DX_BINARY_DIR) + "/apps/p3dxd/p3dxd";

class P3dxdRecord : public test::TempDirTest {
 protected:
  P3dxdRecord() : TempDirTest("p3dxd_record_") {}
};

TEST_F(P3dxdRecord, AFastRunIsRecordedInSimulatedTime) {
  const std::string config = write("p3dx.yaml", "map: " + kSource + "/maps/corridor_test.yaml\n" +
                                                    "waypoints: " + kSource +
                                                    "/maps/corridor_test_mission.txt\n"
                                                    "telemetry: {enabled: false}\n"
                                                    "localization: {mode: odometry}\n");
  const std::string log = (dir_ / "run.lcm").string();
  const std::int64_t started_us = telemetry::wallClockUs();
  const std::string summary = (dir_ / "run.json").string();
  const auto r = test_support::run(kP3dxd + " --config " + config + " --fast --log-level off " +
                                   "--record " + log + " --summary " + summary);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string json = test_support::readText(summary);
  const std::size_t at = json.find("\"duration_s\": ");
  ASSERT_NE(at, std::string::npos) << json;
  const double duration_s = std::stod(json.substr(at + 14));
  ASSERT_GT(duration_s, 30.0);  // the 17 m corridor at 0.3 m/s

  telemetry::LogReader reader(log);
  telemetry::LogEvent event;
  std::vector<std::int64_t> states;
  while (reader.next(event) == telemetry::LogStatus::kOk) {
    if (event.channel != telemetry::kStateChannel) continue;
    states.push_back(event.timestamp_us);
    // Each event at its message's own time.
    p3dx::state_t state;
    ASSERT_TRUE(telemetry::decode(event.data.data(), event.data.size(), state));
    EXPECT_EQ(event.timestamp_us, state.utime);
  }
  ASSERT_GT(states.size(), 100u);
  EXPECT_TRUE(std::is_sorted(states.begin(), states.end()));
  const double span_s = static_cast<double>(states.back() - states.front()) * 1e-6;
  EXPECT_NEAR(span_s, duration_s, 0.5);
  const double rate_hz = static_cast<double>(states.size() - 1) / span_s;
  EXPECT_NEAR(rate_hz, 10.0, 0.5);
  // utime is Unix time (LCM's convention): the simulated time starts at the start's wall clock
  // (it started at 0, the simulated clock's own origin).
  EXPECT_GE(states.front(), started_us);
  EXPECT_LT(states.front(), started_us + 60'000'000);
}

}  // namespace
}  // namespace p3dx
