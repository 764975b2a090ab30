// Round trips on the four public scan-built maps (Willow Garage, Intel lab, MIT Stata basement,
// UT GDC 3rd floor) with the daemon in fast mode, `field` odometry drift and MCL: home within
// 0.15 m, no contact, estimate error at most 0.5 m in at least 95 % of the seeded runs; and on
// Willow Garage with perfect odometry the filter does no worse than dead reckoning. The maps
// are not in this repository: they are read from P3DX_SHARED_MAPS (a CMake cache variable,
// default ../shared/maps beside the source tree); without them the tests are skipped. The
// round-trip waypoints are ours (maps/round_trips/). Figures: docs/localization.md.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"

namespace p3dx::daemon {
namespace {

const std::string kLab = std::string(P3DX_SOURCE_DIR) + "/config/lab.yaml";
const std::string kMaps = P3DX_SHARED_MAPS;
const std::vector<std::string> kMapNames = {"willow_garage", "intel_lab", "mit_stata_basement",
                                            "utexas_gdc3"};
#if defined(__SANITIZE_ADDRESS__)
constexpr int kSeeds = 1;  // the sanitizer build checks memory, not statistics
#else
constexpr int kSeeds = 5;
#endif

bool haveMaps() {
  for (const auto& m : kMapNames) {
    if (!std::filesystem::exists(kMaps + "/" + m + ".yaml")) return false;
  }
  return true;
}

struct Trip {
  std::string map;
  std::vector<std::string> overrides;
  RunSummary summary;
};

RunSummary roundTrip(const std::string& map, std::vector<std::string> overrides) {
  overrides.push_back("map=" + kMaps + "/" + map + ".yaml");
  overrides.push_back("waypoints=" + std::string(P3DX_SOURCE_DIR) + "/maps/round_trips/" + map +
                      ".txt");
  overrides.push_back("telemetry.enabled=false");
  RunOptions options;
  options.fast = true;
  return runDaemon(loadConfig(kLab, overrides), options);
}

// Independent, deterministic runs on every core.
void runAll(std::vector<Trip>& runs) {
  std::atomic<std::size_t> next{0};
  const unsigned n_threads = std::max(2u, std::thread::hardware_concurrency());
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < n_threads; ++t) {
    threads.emplace_back([&] {
      for (std::size_t i = next++; i < runs.size(); i = next++) {
        runs[i].summary = roundTrip(runs[i].map, runs[i].overrides);
      }
    });
  }
  for (auto& t : threads) t.join();
}

bool home(const RunSummary& s) {
  return s.goal_reached && s.final_error_m < 0.15 && s.collisions == 0;
}

TEST(PublicMaps, FieldDriftRoundTripsComeHomeWithTheEstimateWithinHalfAMetre) {
  if (!haveMaps())
    GTEST_SKIP() << "public maps not found in " << kMaps << " (set P3DX_SHARED_MAPS)";
  std::vector<Trip> runs;
  for (const auto& m : kMapNames) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      runs.push_back({m,
                      {"sim.odometry_error=field", "localization.mode=mcl",
                       "sim.seed=" + std::to_string(seed)},
                      {}});
    }
  }
  runAll(runs);
  int good = 0;
  for (const Trip& r : runs) {
    const RunSummary& s = r.summary;
    std::printf(
        "%-20s %s home %d final %.3f est rms %.3f max %.3f drift %.2f contacts %llu, uncertain "
        "%.1f s, lost %.1f s, min ratio %.2f, path relocalizations %llu (max margin %.1f)\n",
        r.map.c_str(), r.overrides.back().c_str(), home(s), s.final_error_m, s.estimate_rms_m,
        s.estimate_max_m, s.odometry_drift_m, static_cast<unsigned long long>(s.collisions),
        s.uncertain_s, s.lost_s, s.min_likelihood_ratio,
        static_cast<unsigned long long>(s.path_relocalizations), s.max_path_margin);
    EXPECT_EQ(s.collisions, 0u) << r.map << " " << r.overrides.back() << "\n" << toHuman(s);
    EXPECT_TRUE(s.goal_reached) << r.map << " " << r.overrides.back() << "\n" << toHuman(s);
    EXPECT_GT(s.odometry_drift_m, 0.5) << r.map << ": the drift was there to correct";
    if (home(s) && s.estimate_max_m <= 0.5) ++good;
  }
  const int n = static_cast<int>(runs.size());
  std::printf("public maps, field drift: %d of %d runs home with the estimate within 0.5 m\n", good,
              n);
  EXPECT_GE(20 * good, 19 * n);  // >= 95 %
}

TEST(PublicMaps, WillowWithPerfectOdometryTheFilterIsNoWorseThanDeadReckoning) {
  if (!haveMaps())
    GTEST_SKIP() << "public maps not found in " << kMaps << " (set P3DX_SHARED_MAPS)";
  std::vector<Trip> runs = {
      {"willow_garage", {"sim.odometry_error=none", "localization.mode=mcl"}, {}},
      {"willow_garage", {"sim.odometry_error=none", "localization.mode=odometry"}, {}}};
  runAll(runs);
  const RunSummary& mcl = runs[0].summary;
  const RunSummary& odo = runs[1].summary;
  EXPECT_TRUE(home(odo)) << toHuman(odo);
  EXPECT_TRUE(home(mcl)) << toHuman(mcl);
  // Home as precisely as dead reckoning (within the goal tolerance), the estimate never far.
  EXPECT_LT(mcl.final_error_m, 0.15);
  EXPECT_LT(mcl.estimate_max_m, 0.25) << toHuman(mcl);
}

}  // namespace
}  // namespace p3dx::daemon
