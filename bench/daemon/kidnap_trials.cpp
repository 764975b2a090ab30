// The kidnapped robot, as a trial (docs/localization.md, "Health and recovery"): the fifth-floor
// lap (`field` odometry error, MCL) with the robot carried (`sim.kidnap`, given as an
// override); per seed, how far it drove from the kidnapping until the estimate was within
// 0.3 m of the truth for 3 s (then the run is stopped), and the run's health figures.
// --finish: the run goes on to its end once found (the outcome says whether the mission was
// completed from the new estimate).
//   kidnap_trials [--finish] SEEDS key=value...   e.g.
//   kidnap_trials 10 'sim.kidnap={at_s: 60, to: [18, 5.5, 0]}'
//       localization.mcl.recovery_alpha_slow=0.001 localization.mcl.recovery_alpha_fast=0.1
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/publisher.hpp"

namespace p3dx::daemon {
namespace {

const std::string kLab = std::string(P3DX_SOURCE_DIR) + "/config/lab.yaml";
constexpr double kCarried = 1.0;  // m in one cycle: the kidnapping (the robot drives 0.03 m)
constexpr double kFound = 0.3;    // m: found again = the estimate within this of the truth ...
constexpr int kFoundFor = 30;     // ... for this many consecutive cycles (3 s)
constexpr double kGiveUp = 60.0;  // m driven after the kidnapping without being found: stop

// Watches P3DX_STATE on the telemetry thread: the distance driven from the kidnapping until
// the estimate is found again; stops the run once found (or given up).
class Watcher final : public telemetry::Publisher {
 public:
  explicit Watcher(bool finish) : finish_(finish) {}

  bool publish(const std::string& channel, const void* data, std::size_t size) override {
    if (channel != telemetry::kStateChannel) return true;
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    p3dx::state_t s{};
    if (!telemetry::decode(std::vector<std::uint8_t>(bytes, bytes + size), s)) return true;
    const double jump = std::hypot(s.true_x - prev_.true_x, s.true_y - prev_.true_y);
    if (have_prev_ && !after_ && jump > kCarried) {
      after_ = true;
      carried_m = jump;
    }
    if (have_prev_ && after_) {
      driven_ += std::hypot(s.odom_x - prev_.odom_x, s.odom_y - prev_.odom_y);
      if (s.est_confidence != 0) ++unsure_cycles;
      const double err = std::hypot(s.true_x - s.pose_x, s.true_y - s.pose_y);
      if (found_after_m < 0.0) {
        if (err < kFound) {
          if (streak_++ == 0) streak_start_m_ = driven_;
          if (streak_ >= kFoundFor) found_after_m = streak_start_m_;
        } else {
          streak_ = 0;
        }
      }
      if ((found_after_m >= 0.0 && !finish_) || (found_after_m < 0.0 && driven_ > kGiveUp)) {
        stop.store(true);
      }
    }
    prev_ = s;
    have_prev_ = true;
    return true;
  }

  std::atomic<bool> stop{false};
  double carried_m = 0.0;       // how far the robot was carried
  double found_after_m = -1.0;  // driven from the kidnapping until found (-1: never)
  int unsure_cycles = 0;        // cycles after the kidnapping not localized

 private:
  bool finish_;
  p3dx::state_t prev_{};
  bool have_prev_ = false, after_ = false;
  double driven_ = 0.0, streak_start_m_ = 0.0;
  int streak_ = 0;
};

struct Kidnapped {
  RunSummary summary;
  double carried_m = 0.0;
  double found_after_m = -1.0;
  int unsure_cycles = 0;
};

Kidnapped runKidnapped(int seed, const std::vector<std::string>& extra, bool finish) {
  std::vector<std::string> o = {"sim.odometry_error=field", "localization.mode=mcl",
                                "sim.seed=" + std::to_string(seed), "telemetry.enabled=true",
                                "telemetry.queue_size=100000"};
  o.insert(o.end(), extra.begin(), extra.end());
  Watcher watcher(finish);
  RunOptions options;
  options.fast = true;
  options.publisher = &watcher;
  options.stop = &watcher.stop;
  Kidnapped k;
  k.summary = runDaemon(loadConfig(kLab, o), options);
  k.carried_m = watcher.carried_m;
  k.found_after_m = watcher.found_after_m;
  k.unsure_cycles = watcher.unsure_cycles;
  return k;
}

std::vector<Kidnapped> runSeeds(int n, const std::vector<std::string>& extra, bool finish) {
  std::vector<Kidnapped> runs(static_cast<std::size_t>(n));
  std::atomic<int> next{0};
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < std::max(2u, std::thread::hardware_concurrency()); ++t) {
    threads.emplace_back([&] {
      for (int i = next++; i < n; i = next++) {
        runs[static_cast<std::size_t>(i)] = runKidnapped(i + 1, extra, finish);
      }
    });
  }
  for (auto& t : threads) t.join();
  return runs;
}

}  // namespace
}  // namespace p3dx::daemon

int main(int argc, char** argv) {
  using namespace p3dx::daemon;
  const bool finish = argc > 1 && std::string(argv[1]) == "--finish";
  const int first = finish ? 2 : 1;
  if (argc <= first || std::atoi(argv[first]) < 1) {
    std::fprintf(stderr, "usage: kidnap_trials [--finish] SEEDS [key=value ...]\n");
    return 2;
  }
  const int n = std::atoi(argv[first]);
  const std::vector<std::string> extra(argv + first + 1, argv + argc);
  int found = 0, collided = 0, completed = 0;
  try {
    const std::vector<Kidnapped> runs = runSeeds(n, extra, finish);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const Kidnapped& k = runs[i];
      const RunSummary& s = k.summary;
      std::printf(
          "seed %zu: carried %.2f m, found after %.1f m, %s, collisions %llu, uncertain "
          "%.1f s, lost %.1f s, recovery particles %llu, min ratio %.2f, sweeps %llu, path checks "
          "%llu, path relocalizations %llu, max margin %.1f, final error %.2f m%s%s\n",
          i + 1, k.carried_m, k.found_after_m, outcomeName(s.outcome),
          static_cast<unsigned long long>(s.collisions), s.uncertain_s, s.lost_s,
          static_cast<unsigned long long>(s.recovery_particles), s.min_likelihood_ratio,
          static_cast<unsigned long long>(s.relocalization_sweeps),
          static_cast<unsigned long long>(s.path_checks),
          static_cast<unsigned long long>(s.path_relocalizations), s.max_path_margin,
          s.final_error_m, s.fault.empty() ? "" : ": ", s.fault.c_str());
      if (k.found_after_m >= 0.0) ++found;
      if (s.collisions > 0) ++collided;
      if (s.outcome == RunOutcome::kGoalReached) ++completed;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kidnap_trials: %s\n", e.what());
    return 1;
  }
  std::printf("found again in %d of %d seeds, %d with a collision\n", found, n, collided);
  if (finish) std::printf("goal reached without a collision in %d of %d seeds\n", completed, n);
  return 0;
}
