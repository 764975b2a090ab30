// One control cycle's compute (windowed nearest point + tracking law + sonar reaction +
// limits) on a fifth-floor-sized reference: the lap of maps/fifth_floor_mission.txt as a
// rounded rectangle 29 x 14 m plus the lab legs, 0.3 m/s, 0.1 s samples (~3300 samples).
//
//   build-<name>/bench/control/control_bench --benchmark_repetitions=5
//
// BM_ControlCycle reports the mean per cycle; BM_ControlCyclePercentiles times each cycle
// with the steady clock and reports p50 and p99 (ns) as counters.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "p3dx/control/limits.hpp"
#include "p3dx/control/nearest_point.hpp"
#include "p3dx/control/sonar_reaction.hpp"
#include "p3dx/control/tracking_law.hpp"

namespace {

using namespace p3dx;

// Straight segments between the lap's corners joined by quarter circles of radius 0.6 m.
trajectory::Trajectory fifthFloorLap() {
  const double v = 0.3, dt = 0.1, r = 0.6;
  struct P {
    double x, y;
  };
  const std::vector<P> corners = {{10.5, 9.0}, {10.5, 5.5}, {34.5, 5.5}, {34.5, 19.5},
                                  {5.5, 19.5}, {5.5, 5.5},  {10.5, 5.5}, {10.5, 9.5}};
  // Dense polyline with arcs, then resampled at v * dt.
  std::vector<P> poly;
  poly.push_back(corners[0]);
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    const P a = corners[i - 1], b = corners[i], c = corners[i + 1];
    const double l1 = std::hypot(b.x - a.x, b.y - a.y), l2 = std::hypot(c.x - b.x, c.y - b.y);
    const P u1{(b.x - a.x) / l1, (b.y - a.y) / l1}, u2{(c.x - b.x) / l2, (c.y - b.y) / l2};
    for (int k = 0; k <= 20; ++k) {  // quadratic Bezier from b - r u1 to b + r u2
      const double t = k / 20.0;
      const P p0{b.x - r * u1.x, b.y - r * u1.y}, p2{b.x + r * u2.x, b.y + r * u2.y};
      poly.push_back({(1 - t) * (1 - t) * p0.x + 2 * (1 - t) * t * b.x + t * t * p2.x,
                      (1 - t) * (1 - t) * p0.y + 2 * (1 - t) * t * b.y + t * t * p2.y});
    }
  }
  poly.push_back(corners.back());
  trajectory::Trajectory traj;
  double s = 0.0, next = 0.0, t = 0.0;
  for (std::size_t i = 1; i < poly.size(); ++i) {
    const double len = std::hypot(poly[i].x - poly[i - 1].x, poly[i].y - poly[i - 1].y);
    if (len <= 0.0) continue;
    const double th = std::atan2(poly[i].y - poly[i - 1].y, poly[i].x - poly[i - 1].x);
    while (next <= s + len) {
      const double f = (next - s) / len;
      traj.push_back({t, poly[i - 1].x + f * (poly[i].x - poly[i - 1].x),
                      poly[i - 1].y + f * (poly[i].y - poly[i - 1].y), th, v, 0.0, 0.0, next});
      next += v * dt;
      t += dt;
    }
    s += len;
  }
  for (std::size_t i = 1; i < traj.size(); ++i) {
    traj[i].omega = geometry::wrapAngle(traj[i].theta - traj[i - 1].theta) / dt;
    traj[i].curvature = traj[i].omega / v;
  }
  return traj;
}

struct Fixture {
  trajectory::Trajectory traj = fifthFloorLap();
  std::vector<geometry::Pose2> poses;
  std::vector<control::SonarRanges> sonar;
  Fixture() {
    for (std::size_t i = 0; i < traj.size(); ++i) {
      const auto& q = traj[i];
      const double off = 0.05 * std::sin(0.01 * static_cast<double>(i));
      poses.push_back({q.x - off * std::sin(q.theta), q.y + off * std::cos(q.theta),
                       q.theta + 0.02 * std::cos(0.013 * static_cast<double>(i))});
      control::SonarRanges r;
      for (std::size_t k = 0; k < r.size(); ++k) {
        r[k] = 0.2 + 0.5 * std::abs(std::sin(0.07 * static_cast<double>(i + 3 * k)));
      }
      sonar.push_back(r);
    }
  }
};

struct CycleState {
  control::NearestPointState np;
  control::Twist last;
};

inline control::Twist cycle(const Fixture& f, std::size_t k, CycleState& st) {
  static const control::NearestPointParams np_params;
  static const control::TrackingLawParams law;
  static const control::SonarParams sonar_params;
  static const control::VelocityLimits limits;
  st.np = control::nearestPoint(st.np, f.traj, f.poses[k], np_params).state;
  const control::SonarReaction s = control::sonarReaction(f.sonar[k], sonar_params);
  const control::Reference ref =
      control::scaleReference(control::referenceFromSample(f.traj[st.np.index]), s.v_scale);
  control::TrackingOutput out = control::trackingLaw(ref, f.poses[k], law, s.inhibit);
  out.command.omega += s.omega_correction;
  st.last = control::applyLimits(out.command, st.last, 0.1, limits);
  return st.last;
}

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_ControlCycle(benchmark::State& state) {
  const Fixture& f = fixture();
  CycleState st;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cycle(f, k, st));
    if (++k == f.traj.size()) {
      k = 0;
      st = CycleState{};
    }
  }
  state.counters["samples"] = static_cast<double>(f.traj.size());
}
BENCHMARK(BM_ControlCycle);

void BM_ControlCyclePercentiles(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<double> ns;
  ns.reserve(1 << 20);
  CycleState st;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(cycle(f, k, st));
    const auto t1 = std::chrono::steady_clock::now();
    if (ns.size() < ns.capacity())
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    if (++k == f.traj.size()) {
      k = 0;
      st = CycleState{};
    }
  }
  std::sort(ns.begin(), ns.end());
  if (!ns.empty()) {
    state.counters["p50_ns"] = ns[ns.size() / 2];
    state.counters["p99_ns"] = ns[std::min(ns.size() - 1, ns.size() * 99 / 100)];
    state.counters["max_ns"] = ns.back();
  }
}
BENCHMARK(BM_ControlCyclePercentiles);

}  // namespace

BENCHMARK_MAIN();
