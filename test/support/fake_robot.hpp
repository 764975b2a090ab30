#pragma once
/// @file
/// The daemon tests' robot: an exact unicycle on a test clock, with scriptable faults (a slow
/// cycle, a lost link, a bumper, a stuck robot) and a hook on every read. Odometry = truth
/// (the odometry frame at the start); every sonar reads "no echo", stamped now.

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/trajectory/trajectory.hpp"

namespace p3dx::test {

/// Simulated time that a test (or the fake robot "computing") can also move forward.
class TestClock final : public robot::Clock {
 public:
  double now() const override { return now_; }
  void sleepUntil(double t) override {
    if (t > now_) now_ = t;
  }
  void advance(double dt) { now_ += dt; }

 private:
  double now_ = 0.0;
};

/// See the file comment. Public fields script the faults and record what the loop did.
class FakeRobot final : public robot::RobotInterface {
 public:
  explicit FakeRobot(TestClock& clock) : clock_(clock) {}
  robot::Status configure() override { return robot::Status::kOk; }
  robot::Status activate() override { return robot::Status::kOk; }
  robot::Status read(robot::RobotState& state) override {
    integrate();
    reads.push_back(clock_.now());
    if (on_read) on_read(reads.size());
    if (reads.size() == slow_cycle) clock_.advance(slow_seconds);  // an expensive cycle
    const double t = clock_.now();
    if (t >= fail_from && t < fail_until) return robot::Status::kError;
    state.stamp_s = t;
    state.odom = pose_;
    state.v = cmd_.v;
    state.omega = cmd_.omega;
    state.bumped = t >= bump_at;
    for (auto& s : state.sonar) s = {robot::kSonarMaxRange, t};
    return robot::Status::kOk;
  }
  robot::Status write(const robot::VelocityCommand& c) override {
    integrate();
    commands.push_back(c);
    command_times.push_back(clock_.now());
    if (!frozen) cmd_ = c;
    return robot::Status::kOk;
  }
  robot::Status deactivate() override { return robot::Status::kOk; }
  std::string name() const override { return "fake"; }
  std::string lastError() const override { return ""; }

  const geometry::Pose2& pose() const { return pose_; }

  std::vector<double> reads, command_times;  ///< loop-clock times of each read / write
  std::vector<robot::VelocityCommand> commands;
  /// Called at every read with its 1-based index, before the state is taken.
  std::function<void(std::size_t)> on_read;
  std::size_t slow_cycle = 0;  ///< 1-based read index that takes slow_seconds
  double slow_seconds = 0.0;
  double fail_from = 1e9, fail_until = 1e9;  ///< reads fail (kError) in [fail_from, fail_until)
  double bump_at = 1e9;                      ///< the bumper is pressed from this time on
  bool frozen = false;                       ///< ignores commands (a stuck robot)

 private:
  void integrate() {
    const double dt = clock_.now() - last_t_;
    last_t_ = clock_.now();
    if (dt <= 0.0) return;
    const double th = pose_.theta;
    if (std::fabs(cmd_.omega) < 1e-9) {
      pose_.x += cmd_.v * dt * std::cos(th);
      pose_.y += cmd_.v * dt * std::sin(th);
    } else {
      const double r = cmd_.v / cmd_.omega;
      pose_.theta = geometry::wrapAngle(th + cmd_.omega * dt);
      pose_.x += r * (std::sin(th + cmd_.omega * dt) - std::sin(th));
      pose_.y -= r * (std::cos(th + cmd_.omega * dt) - std::cos(th));
    }
  }
  TestClock& clock_;
  geometry::Pose2 pose_;
  robot::VelocityCommand cmd_;
  double last_t_ = 0.0;
};

/// A straight reference along +x from (1, 2): @p samples + 1 samples 0.1 s and 0.03 m apart
/// (0.3 m/s), for a FakeRobot started at (1, 2) facing +x.
inline trajectory::Trajectory lineAlongX(int samples) {
  trajectory::Trajectory t;
  for (int i = 0; i <= samples; ++i) {
    trajectory::Sample s;
    s.t = 0.1 * i;
    s.x = 1.0 + 0.03 * i;
    s.y = 2.0;
    s.v = 0.3;
    s.s = 0.03 * i;
    t.push_back(s);
  }
  return t;
}

}  // namespace p3dx::test
