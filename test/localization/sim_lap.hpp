#pragma once
// Test and trial support: drives the simulator (p3dx::sim::Simulator on a ManualClock) through
// mission waypoints with the tests' waypoint follower on a localizer's ESTIMATE (closed loop, as
// the daemon does), and measures the estimate against the simulator's truth.

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "p3dx/localization/localizer.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/sim/simulator.hpp"
#include "support/waypoint_follower.hpp"

namespace p3dx::localization::testing {

struct LapOptions {
  double cruise = 0.4;     // m/s
  double max_omega = 0.8;  // rad/s
  double max_time = 1500.0;
  double rate_hz = 10.0;
  // End the lap at the first collision (a test that only needs to know the lap fails: without
  // it a robot stuck against a wall pushes on until max_time).
  bool stop_on_collision = false;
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
  test_support::WaypointFollower follower(wp, opt.cruise, opt.max_omega);
  using Step = test_support::WaypointFollower::Step;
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
    if (opt.stop_on_collision && simulator.truth().collisions > 0) break;
    double v = 0.0;
    double omega = 0.0;
    const Step step = follower.step(est, v, omega);
    if (step == Step::kArrived) {
      res.reached = true;
      break;
    }
    if (step == Step::kNextWaypoint) continue;
    simulator.write({v, omega});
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
