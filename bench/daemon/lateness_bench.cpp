// Loop lateness in real time: the daemon drives the simulated lab lap (config/lab.yaml, MCL on
// its own thread, telemetry into memory) at 50 Hz on CLOCK_MONOTONIC for a fixed time, then is
// stopped; prints the loop figures and how the loop thread was set up. Usage:
// daemon_lateness_bench [seconds=60] [rate_hz=100] [rt_priority=0] [key=value ...] (a priority
// > 0 asks for SCHED_FIFO, granted only with CAP_SYS_NICE; the key=value pairs are config
// overrides, e.g. control.timer_slack_ns=50000 control.lock_memory=false control.cpu=1
// control.wake_spin_us=300).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const std::string rate = argc > 2 ? argv[2] : "100";
  const std::string priority = argc > 3 ? argv[3] : "0";
  std::vector<std::string> overrides = {"control.rate_hz=" + rate, "sim.realtime=true",
                                        "telemetry.enabled=true", "telemetry.queue_size=1024",
                                        "control.realtime_priority=" + priority};
  for (int i = 4; i < argc; ++i) overrides.emplace_back(argv[i]);
  const auto config =
      p3dx::daemon::loadConfig(std::string(P3DX_SOURCE_DIR) + "/config/lab.yaml", overrides);
  p3dx::telemetry::MemoryPublisher publisher;
  std::atomic<bool> stop{false};
  p3dx::daemon::RunOptions options;
  options.publisher = &publisher;
  options.stop = &stop;
  p3dx::daemon::RunSummary s;
  std::thread run([&] { s = p3dx::daemon::runDaemon(config, options); });
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  stop.store(true);
  run.join();
  const auto& l = s.loop;
  std::printf(
      "rate %s Hz, %.1f s, %llu cycles, SCHED_FIFO %s: period mean %.6f s, lateness p50 %.1f us "
      "p99 %.1f us max %.1f us, compute p50 %.1f us p99 %.1f us max %.1f us, overruns %llu; "
      "timer slack %ld ns, wake spin %d us, memory locked %s, cpu %d\n",
      rate.c_str(), s.duration_s, static_cast<unsigned long long>(l.cycles),
      s.realtime_scheduling ? "yes" : "no", l.period_mean_s, l.lateness_p50_s * 1e6,
      l.lateness_p99_s * 1e6, l.lateness_max_s * 1e6, l.compute_p50_s * 1e6, l.compute_p99_s * 1e6,
      l.compute_max_s * 1e6, static_cast<unsigned long long>(l.overruns), s.timer_slack_ns,
      s.wake_spin_us, s.memory_locked ? "yes" : "no", s.cpu);
  return 0;
}
