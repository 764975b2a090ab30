#pragma once
// Test and trial support: drives the simulator (p3dx::sim::Simulator on a ManualClock) through
// mission waypoints with a simple heading controller on a localizer's ESTIMATE (closed loop, as
// the daemon does), and measures the estimate against the simulator's truth.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "p3dx/localization/localizer.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/sim/simulator.hpp"

namespace p3dx::localization::testing {

// `x y` per line, `#` comments.
inline std::vector<Eigen::Vector2d> readWaypoints(const std::string& path) {
  std::vector<Eigen::Vector2d> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    double x = 0.0, y = 0.0;
    if (ls >> x >> y) out.emplace_back(x, y);
  }
  return out;
}

// The initial pose: at the first waypoint, heading to the second.
inline geometry::Pose2 startPose(const std::vector<Eigen::Vector2d>& wp) {
  const Eigen::Vector2d d = wp[1] - wp[0];
  return {wp[0].x(), wp[0].y(), std::atan2(d.y(), d.x())};
}

struct LapOptions {
  double cruise = 0.4;     // m/s
  double max_omega = 0.8;  // rad/s
  double max_time = 1500.0;
  double rate_hz = 10.0;
  // Called every cycle with (time, truth, estimate, odometry pose in the world).
  std::function<void(double, const geometry::Pose2&, const geometry::Pose2&,
                     const geometry::Pose2&)>
      trace;
};

struct LapResult {
  bool reached = false;        // the estimate reached the goal (within 0.05 m)
  double final_error_m = 0.0;  // true pose to the last waypoint
  double estimate_rms_m = 0.0;
  double estimate_max_m = 0.0;
  double estimate_max_after_5m = 0.0;
  double error_at_5m = -1.0;
  double odometry_drift_m = 0.0;
  int collisions = 0;
  double travelled_m = 0.0;
  double duration_s = 0.0;
  int cycles = 0;
};

// `make` builds the localizer once the simulator exists: Localizer& make(...)
inline LapResult runLap(const map::OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& wp,
                        const sim::SimParams& sim_params, Localizer& loc,
                        const LapOptions& opt = {}) {
  robot::ManualClock clock;
  sim::Simulator simulator(grid, sim_params, clock);
  LapResult res;
  if (simulator.configure() != robot::Status::kOk || simulator.activate() != robot::Status::kOk) {
    return res;
  }
  const double dt = 1.0 / opt.rate_hz;
  std::size_t target = 1;
  double t = clock.now();
  double sum_sq = 0.0;
  geometry::Pose2 last_truth = simulator.truePose();
  robot::RobotState state;
  while (t < opt.max_time) {
    t += dt;
    clock.sleepUntil(t);
    if (simulator.read(state) != robot::Status::kOk) continue;
    loc.update(state.odom, state.sonar, state.stamp_s);
    const geometry::Pose2 est = loc.estimate();
    const geometry::Pose2 truth = simulator.truePose();
    res.travelled_m += geometry::distance(truth, last_truth);
    last_truth = truth;
    const double e = geometry::distance(est, truth);
    if (opt.trace) opt.trace(t, truth, est, simulator.truth().odometry_world);
    sum_sq += e * e;
    ++res.cycles;
    res.estimate_max_m = std::max(res.estimate_max_m, e);
    if (res.travelled_m >= 5.0) {
      if (res.error_at_5m < 0.0) res.error_at_5m = e;
      res.estimate_max_after_5m = std::max(res.estimate_max_after_5m, e);
    }
    const Eigen::Vector2d to = wp[target] - Eigen::Vector2d(est.x, est.y);
    const bool last = target + 1 == wp.size();
    if (to.norm() < (last ? 0.05 : 0.3)) {
      if (last) {
        res.reached = true;
        break;
      }
      ++target;
      continue;
    }
    const double he = geometry::wrapAngle(std::atan2(to.y(), to.x()) - est.theta);
    const double c = std::max(0.0, std::cos(he));
    double v = opt.cruise * c * c * c;
    if (last) v = std::min(v, 0.5 * to.norm());
    simulator.write({v, std::clamp(1.5 * he, -opt.max_omega, opt.max_omega)});
  }
  simulator.write({0.0, 0.0});
  clock.sleepUntil(t + 1.0);
  simulator.update();
  const sim::SimTruth truth = simulator.truth();
  res.final_error_m = (Eigen::Vector2d(truth.true_pose.x, truth.true_pose.y) - wp.back()).norm();
  res.odometry_drift_m = truth.odometry_drift_m;
  res.collisions = truth.collisions;
  res.duration_s = t;
  res.estimate_rms_m = res.cycles > 0 ? std::sqrt(sum_sq / res.cycles) : 0.0;
  return res;
}

}  // namespace p3dx::localization::testing
