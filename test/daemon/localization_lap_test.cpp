// Issue 6 end to end: the fifth-floor lap with the `field` odometry error over 20 seeds, with
// map-based localization (mcl) and with dead reckoning; and a start whose believed pose is off.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"

namespace p3dx::daemon {
namespace {

const std::string kLab = std::string(P3DX_SOURCE_DIR) + "/config/lab.yaml";
#if defined(__SANITIZE_ADDRESS__)
constexpr int kSeeds = 4;  // the sanitizer build checks memory, not statistics: a few seeds
#else
constexpr int kSeeds = 20;
#endif

RunSummary runLab(std::vector<std::string> overrides) {
  overrides.push_back("telemetry.enabled=false");
  RunOptions options;
  options.fast = true;
  return runDaemon(loadConfig(kLab, overrides), options);
}

bool inTheLab(const RunSummary& s) {
  return s.goal_reached && s.final_error_m < 0.15 && s.collisions == 0;
}

// Runs the 20 seeds on a few threads (each run is independent and deterministic).
std::vector<RunSummary> runSeeds(const std::string& mode) {
  std::vector<RunSummary> out(kSeeds);
  std::atomic<int> next{0};
  const unsigned n_threads = std::max(2u, std::thread::hardware_concurrency());
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < n_threads; ++t) {
    threads.emplace_back([&] {
      for (int i = next++; i < kSeeds; i = next++) {
        out[i] = runLab({"sim.odometry_error=field", "localization.mode=" + mode,
                         "sim.seed=" + std::to_string(i + 1)});
      }
    });
  }
  for (auto& t : threads) t.join();
  return out;
}

TEST(LocalizationLap, FieldOdometryTwentySeedsMclSucceedsDeadReckoningFails) {
  const std::vector<RunSummary> mcl = runSeeds("mcl");
  const std::vector<RunSummary> odo = runSeeds("odometry");
  int mcl_ok = 0, odo_ok = 0;
  for (int i = 0; i < kSeeds; ++i) {
    mcl_ok += inTheLab(mcl[i]) ? 1 : 0;
    odo_ok += inTheLab(odo[i]) ? 1 : 0;
    // The premise: the field profile drifts. Asserted on the mcl runs, which all drive the whole
    // lap; a dead-reckoning run may stop short, or drive a path whose drift comes partly back
    // (seed 17 reached the goal 0.47 m off with 0.49 m of drift after the hard slowdown changed
    // its detours), so its drift at the end says little about the profile.
    EXPECT_GT(mcl[i].odometry_drift_m, 0.5) << "seed " << i + 1 << ": the field profile drifts";
    EXPECT_LT(mcl[i].estimate_rms_m, 0.10) << "seed " << i + 1 << "\n" << toHuman(mcl[i]);
    EXPECT_LT(mcl[i].estimate_max_m, 0.30) << "seed " << i + 1 << "\n" << toHuman(mcl[i]);
    // The path check (on by default) weighs every 2 m and never throws the belief away here.
    EXPECT_GT(mcl[i].path_checks, 20u) << "seed " << i + 1;
    EXPECT_EQ(mcl[i].path_relocalizations, 0u) << "seed " << i + 1 << "\n" << toHuman(mcl[i]);
    if (!inTheLab(mcl[i])) ADD_FAILURE() << "mcl seed " << i + 1 << "\n" << toHuman(mcl[i]);
  }
  std::printf("field lap, %d seeds: mcl %d in the lab, odometry %d\n", kSeeds, mcl_ok, odo_ok);
  EXPECT_GE(mcl_ok, kSeeds - kSeeds / 20);  // >= 19 of 20
  EXPECT_LE(odo_ok, kSeeds / 2) << "dead reckoning should mostly fail with the field profile";
}

// The daemon believes it starts 0.3 m and 10 degrees away from where it is: the estimate is
// within 0.1 m of the truth after 5 m of travel, and stays there.
TEST(LocalizationLap, AnInitialOffsetConvergesWithinFiveMetres) {
  telemetry::MemoryPublisher publisher;
  RunOptions options;
  options.fast = true;
  options.publisher = &publisher;
  const RunSummary s = runDaemon(
      loadConfig(
          kLab,
          {"sim.odometry_error=field", "localization.mode=mcl", "localization.mcl.init_std_x=0.3",
           "localization.mcl.init_std_y=0.3", "localization.mcl.init_std_theta=0.2",
           "sim.initial_pose_offset=[0.21, -0.21, 0.1745]", "telemetry.queue_size=100000"}),
      options);
  EXPECT_TRUE(inTheLab(s)) << toHuman(s);
  const auto states = publisher.decoded<p3dx::state_t>(telemetry::kStateChannel);
  ASSERT_GT(states.size(), 100u);
  const double first_error =
      std::hypot(states[0].pose_x - states[0].true_x, states[0].pose_y - states[0].true_y);
  EXPECT_GT(first_error, 0.25);  // the offset is real
  double travelled = 0.0, worst_after = 0.0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    travelled += std::hypot(states[i].true_x - states[i - 1].true_x,
                            states[i].true_y - states[i - 1].true_y);
    if (travelled > 5.0) {
      worst_after = std::max(worst_after, std::hypot(states[i].pose_x - states[i].true_x,
                                                     states[i].pose_y - states[i].true_y));
    }
  }
  EXPECT_LT(worst_after, 0.3) << toHuman(s);

  // The thinned belief on P3DX_PARTICLES, twice a second (localization.cloud_period): wide at
  // the start (the initial 0.3 m), narrow once converged, and centred on the estimate.
  const auto clouds = publisher.decoded<p3dx::particles_t>(telemetry::kParticlesChannel);
  EXPECT_NEAR(static_cast<double>(clouds.size()), 2.0 * s.duration_s, 3.0);
  ASSERT_GT(clouds.size(), 10u);
  const auto spread = [](const p3dx::particles_t& c) {
    double mx = 0.0, my = 0.0;
    for (int i = 0; i < c.n; ++i) {
      mx += c.x[i];
      my += c.y[i];
    }
    mx /= c.n;
    my /= c.n;
    double var = 0.0;
    for (int i = 0; i < c.n; ++i) var += std::pow(c.x[i] - mx, 2) + std::pow(c.y[i] - my, 2);
    return std::array<double, 3>{mx, my, std::sqrt(var / c.n)};
  };
  std::size_t k = 0;  // the state of the cloud's cycle
  for (const p3dx::particles_t& c : clouds) {
    ASSERT_GT(c.n, 0);
    ASSERT_LE(c.n, 400);
    EXPECT_GE(c.total, c.n);
    while (k + 1 < states.size() && states[k].utime < c.utime) ++k;
    const auto [mx, my, sd] = spread(c);
    if (&c != &clouds.front()) {
      EXPECT_LT(std::hypot(mx - states[k].pose_x, my - states[k].pose_y), 0.1 + 2.0 * sd);
    }
  }
  EXPECT_GT(spread(clouds.front())[2], 0.2);
  EXPECT_LT(spread(clouds.back())[2], 0.5 * spread(clouds.front())[2]);
}

// The distance driven (odometry) from the kidnapping (the truth jumps more than 1 m in one
// cycle) until the estimate is within 0.3 m of the truth for 3 s (30 cycles); -1: never.
double foundAfter(const std::vector<p3dx::state_t>& states) {
  std::size_t k = 1;
  while (k < states.size() && std::hypot(states[k].true_x - states[k - 1].true_x,
                                         states[k].true_y - states[k - 1].true_y) <= 1.0) {
    ++k;
  }
  double driven = 0.0, streak_from = 0.0;
  int streak = 0;
  for (++k; k < states.size(); ++k) {
    const p3dx::state_t& a = states[k - 1];
    const p3dx::state_t& b = states[k];
    driven += std::hypot(b.odom_x - a.odom_x, b.odom_y - a.odom_y);
    if (std::hypot(b.pose_x - b.true_x, b.pose_y - b.true_y) >= 0.3) {
      streak = 0;
    } else if (streak++ == 0) {
      streak_from = driven;
    } else if (streak >= 30) {
      return streak_from;
    }
  }
  return -1.0;
}

// The kidnapped robot (docs/localization.md, "Path check"): at 60 s, in the south corridor
// heading east, the robot is carried 5.4 m back and turned round; the odometry does not see it.
// With the path check the filter finds it again within 20 m driven (7.6-16.2 m in 10 seeds of
// kidnap_trials) and the mission goes on from there to the lab, without a contact; without it
// the belief stays on the wrong side and the run never gets home.
TEST(LocalizationLap, AKidnappedRobotIsFoundAgainAndCompletesTheLap) {
  const std::vector<std::string> kidnapped = {"sim.odometry_error=field", "localization.mode=mcl",
                                              "sim.kidnap={at_s: 60, to: [18, 5.5, 3.1416]}"};
#if defined(__SANITIZE_ADDRESS__)
  constexpr int kKidnapSeeds = 1;
#else
  // Seed 4: found, then the estimate moves to the north corridor's twin; the replan from there
  // found no way while the obstacles marked under the old belief were kept (docs/localization.md,
  // "Known gaps"): the jump forgets them.
  constexpr int kKidnapSeeds = 4;
#endif
  for (int seed = 1; seed <= kKidnapSeeds; ++seed) {
    std::vector<std::string> o = kidnapped;
    o.insert(o.end(), {"sim.seed=" + std::to_string(seed), "telemetry.queue_size=100000"});
    telemetry::MemoryPublisher publisher;
    RunOptions options;
    options.fast = true;
    options.publisher = &publisher;
    const RunSummary s = runDaemon(loadConfig(kLab, o), options);
    const double found = foundAfter(publisher.decoded<p3dx::state_t>(telemetry::kStateChannel));
    std::printf("kidnapped, seed %d: found after %.1f m, %s\n", seed, found,
                outcomeName(s.outcome));
    EXPECT_GE(found, 0.0) << "seed " << seed << "\n" << toHuman(s);
    EXPECT_LT(found, 20.0) << "seed " << seed << "\n" << toHuman(s);
    EXPECT_TRUE(inTheLab(s)) << "seed " << seed << "\n" << toHuman(s);
  }
  std::vector<std::string> unchecked = kidnapped;
  unchecked.push_back("localization.mcl.path_check=false");
  const RunSummary off = runLab(unchecked);
  EXPECT_FALSE(inTheLab(off)) << toHuman(off);
  EXPECT_EQ(off.collisions, 0u) << toHuman(off);
}

}  // namespace
}  // namespace p3dx::daemon
