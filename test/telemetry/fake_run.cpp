/// p3dx_fake_run: publishes a synthetic run (plan, state, sonar, status) through the telemetry
/// library, for the tests of p3spy and p3report without the daemon.
///
///   p3dx_fake_run (--url URL | --record FILE) [--cycles N] [--rate HZ] [--realtime]
///
/// The robot drives a 10 m x 6 m rounded rectangle at 0.4 m/s: the truth weaves a few cm around
/// the reference, odometry drifts, sonar ranges dip into the danger distances now and then.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "p3dx/telemetry/lcm_publisher.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Point at arc length s along a rounded rectangle (straight sides 8 x 4 m, corner radius 1 m).
void loopPoint(double s, double& x, double& y, double& theta, double& kappa) {
  const double a = 8.0, b = 4.0, r = 1.0, quarter = kPi * r / 2.0;
  const double segments[8] = {a, quarter, b, quarter, a, quarter, b, quarter};
  double total = 0;
  for (double seg : segments) total += seg;
  s = std::fmod(s, total);
  double x0 = 1.0, y0 = 0.0, th = 0.0;
  for (int i = 0; i < 8; ++i) {
    const double len = segments[i];
    if (s <= len || i == 7) {
      if (i % 2 == 0) {
        x = x0 + s * std::cos(th);
        y = y0 + s * std::sin(th);
        kappa = 0.0;
        theta = th;
      } else {
        const double phi = s / r;
        x = x0 + r * (std::sin(th + phi) - std::sin(th));
        y = y0 - r * (std::cos(th + phi) - std::cos(th));
        theta = th + phi;
        kappa = 1.0 / r;
      }
      theta = std::atan2(std::sin(theta), std::cos(theta));
      return;
    }
    s -= len;
    if (i % 2 == 0) {
      x0 += len * std::cos(th);
      y0 += len * std::sin(th);
    } else {
      x0 += r * (std::sin(th + kPi / 2) - std::sin(th));
      y0 -= r * (std::cos(th + kPi / 2) - std::cos(th));
      th += kPi / 2;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string url;
  std::string record;
  int cycles = 300;
  double rate_hz = 10.0;
  bool realtime = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--url" && has_value) {
      url = argv[++i];
    } else if (arg == "--record" && has_value) {
      record = argv[++i];
    } else if (arg == "--cycles" && has_value) {
      cycles = std::atoi(argv[++i]);
    } else if (arg == "--rate" && has_value) {
      rate_hz = std::atof(argv[++i]);
    } else if (arg == "--realtime") {
      realtime = true;
    } else {
      std::fprintf(stderr,
                   "usage: %s (--url URL | --record FILE) [--cycles N] [--rate HZ] "
                   "[--realtime]\n",
                   argv[0]);
      return 1;
    }
  }
  if (url.empty() == record.empty() || cycles <= 0 || rate_hz <= 0) {
    std::fprintf(stderr, "%s: give exactly one of --url and --record, cycles and rate > 0\n",
                 argv[0]);
    return 1;
  }
  using namespace p3dx::telemetry;
  const double dt = 1.0 / rate_hz;
  std::unique_ptr<Publisher> publisher;
  std::int64_t sim_us = 0;
  if (!url.empty()) {
    publisher = std::make_unique<LcmPublisher>(url);
  } else {
    // Stamped with the messages' simulated time, as the daemon would in fast simulation.
    publisher = std::make_unique<LogPublisher>(record, LogStamp::kMessageUtime);
  }
  TelemetryWorkerOptions options;
  options.capacity = 1024;
  TelemetryWorker worker(*publisher, options);

  const double v = 0.4;
  p3dx::plan_t plan{};
  const int n = static_cast<int>(std::ceil(cycles * dt / 0.1)) + 1;
  plan.n = n;
  for (int i = 0; i < n; ++i) {
    double x, y, th, k;
    const double s = v * 0.1 * i;
    loopPoint(s, x, y, th, k);
    plan.t.push_back(0.1 * i);
    plan.x.push_back(x);
    plan.y.push_back(y);
    plan.theta.push_back(th);
    plan.v.push_back(v);
    plan.omega.push_back(v * k);
    plan.s.push_back(s);
  }
  plan.n_waypoints = 4;
  plan.waypoint_x = {1.0, 9.0, 9.0, 1.0};
  plan.waypoint_y = {0.0, 0.0, 6.0, 6.0};
  worker.offer(plan);

  const double angles_deg[8] = {90, 50, 30, 10, -10, -30, -50, -90};
  const auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < cycles; ++c) {
    const double t = c * dt;
    sim_us = static_cast<std::int64_t>(std::llround(t * 1e6));
    double rx, ry, rth, k;
    loopPoint(v * t, rx, ry, rth, k);
    const double lateral = 0.05 * std::sin(0.7 * t);
    p3dx::state_t s{};
    s.utime = sim_us;
    s.ref_x = rx;
    s.ref_y = ry;
    s.ref_theta = rth;
    s.ref_index = static_cast<int>(t / 0.1);
    s.ref_s = v * t;
    s.ref_t = t;
    s.has_truth = true;
    s.true_x = rx - lateral * std::sin(rth);
    s.true_y = ry + lateral * std::cos(rth);
    s.true_theta = rth + 0.02 * std::cos(0.7 * t);
    s.odom_x = s.true_x + 0.004 * t;
    s.odom_y = s.true_y - 0.002 * t;
    s.odom_theta = s.true_theta + 0.001 * t;
    s.has_estimate = true;
    s.pose_x = s.true_x + 0.01 * std::sin(1.3 * t);
    s.pose_y = s.true_y + 0.01 * std::cos(1.1 * t);
    s.pose_theta = s.true_theta;
    s.est_std_x = s.est_std_y = 0.03;
    s.est_std_theta = 0.02;
    s.e_x = 0.0;
    s.e_y = -lateral;
    s.e_theta = rth - s.true_theta;
    s.v_ref = v;
    s.omega_ref = v * k;
    s.v_cmd = v;
    s.omega_cmd = s.omega_ref + 0.5 * s.e_y + 0.8 * s.e_theta;
    s.v_meas = v * (1.0 + 0.01 * std::sin(3.0 * t));
    s.omega_meas = s.omega_cmd * 0.98;

    p3dx::sonar_t sonar{};
    sonar.utime = sim_us;
    int level = 0;
    for (int i = 0; i < 8; ++i) {
      const double base = 0.25 + 1.2 * (1.0 + std::sin(0.2 * t + 0.9 * i));
      sonar.range[i] = std::min(5.0, base);
      sonar.range_utime[i] = sim_us - 40000 * (7 - i);
      sonar.angle[i] = angles_deg[i] * kPi / 180.0;
      const double l2 = (i == 0 || i == 7) ? 0.25 : 0.35;
      sonar.danger[i] = sonar.range[i] < l2 ? 2 : (sonar.range[i] < 0.45 ? 1 : 0);
      level = std::max(level, static_cast<int>(sonar.danger[i]));
    }
    sonar.danger_level = static_cast<std::int8_t>(level);
    s.danger_level = sonar.danger_level;
    s.sonar_adjust = level == 2 ? 0.1 : 0.0;
    worker.offer(s);
    worker.offer(sonar);
    if (c % static_cast<int>(std::max(1.0, rate_hz)) == 0 || c == cycles - 1) {
      p3dx::status_t st{};
      st.utime = sim_us;
      st.mode = c == cycles - 1 ? p3dx::status_t::MODE_DONE : p3dx::status_t::MODE_TRACKING;
      st.progress = static_cast<double>(c + 1) / cycles;
      st.period = dt;
      st.cycles = c + 1;
      st.telemetry_dropped = static_cast<std::int64_t>(worker.dropped());
      worker.offer(st);
    }
    if (realtime) {
      std::this_thread::sleep_until(t0 + std::chrono::duration<double>((c + 1) * dt));
    } else if (c % 64 == 63) {
      worker.flush(10.0);  // fast mode: keep the queue from overflowing
    }
  }
  plan.utime = sim_us;
  worker.offer(plan);  // again at the end, as the daemon does on request
  worker.stop();
  if (worker.dropped() > 0 || worker.errors() > 0) {
    std::fprintf(stderr, "p3dx_fake_run: %llu dropped, %llu errors\n",
                 static_cast<unsigned long long>(worker.dropped()),
                 static_cast<unsigned long long>(worker.errors()));
    return 2;
  }
  return 0;
}
