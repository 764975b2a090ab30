// The control loop against a fake robot on a test clock: deadlines, overruns, link faults,
// stop requests, no progress, and telemetry that never stalls the loop.
#include "p3dx/daemon/control_loop.hpp"

#include <atomic>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/localization/localization_runner.hpp"
#include "p3dx/localization/odometry_only.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"
#include "p3dx/telemetry/telemetry_worker.hpp"
#include "support/blocking_publisher.hpp"
#include "support/fake_robot.hpp"

namespace p3dx::daemon {
namespace {

using test::FakeRobot;
using test::TestClock;

struct Fixture {
  TestClock clock;
  FakeRobot robot{clock};
  trajectory::Trajectory reference = test::lineAlongX(100);
  control::TrackerParams control;
  control::SonarReactionParams sonar;
  LoopOptions options;
  std::atomic<bool> stop{false};
  LoopWiring wiring() {
    LoopWiring w;
    w.robot = &robot;
    w.clock = &clock;
    w.reference = &reference;
    w.goal = {4.0, 2.0};
    w.initial_pose = {1.0, 2.0, 0.0};
    w.stop = &stop;
    return w;
  }
};

TEST(ControlLoop, FollowsALineIntoTheGoalOnAbsoluteDeadlines) {
  Fixture f;
  ControlLoop loop(f.wiring(), f.control, f.sonar, f.options);
  const RunSummary s = loop.run();
  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached) << toHuman(s);
  EXPECT_LT(s.final_pose_error_m, f.control.goal_tolerance);
  EXPECT_NEAR(f.robot.pose().x, 3.0, 0.15);  // odometry frame: 3 m from the start
  EXPECT_EQ(s.loop.overruns, 0u);
  EXPECT_DOUBLE_EQ(s.loop.lateness_max_s, 0.0);
  ASSERT_GT(f.robot.reads.size(), 10u);
  for (std::size_t i = 0; i < f.robot.reads.size(); ++i) {
    EXPECT_NEAR(f.robot.reads[i], 0.1 * static_cast<double>(i), 1e-9) << "cycle " << i;
  }
  EXPECT_DOUBLE_EQ(f.robot.commands.back().v, 0.0);  // stopped at the end
  EXPECT_DOUBLE_EQ(f.robot.commands.back().omega, 0.0);
  EXPECT_EQ(s.loop.cycles, f.robot.reads.size());
}

// Dead reckoning that reports a fixed confidence (what a filter would say).
class FixedConfidence final : public localization::Localizer {
 public:
  FixedConfidence(const geometry::Pose2& initial, localization::Confidence c) : odo_(initial) {
    health_.confidence = c;
  }
  void update(const geometry::Pose2& o, const localization::SonarArray& s, double t) override {
    odo_.update(o, s, t);
  }
  geometry::Pose2 estimate() const override { return odo_.estimate(); }
  geometry::Pose2 correction() const override { return odo_.correction(); }
  localization::Spread spread() const override { return {}; }
  localization::Health health() const override { return health_; }
  bool resetTo(const geometry::Pose2&, double, double, double) override { return false; }
  bool resetGlobal() override { return false; }
  std::uint64_t filterUpdates() const override { return 0; }
  std::string name() const override { return "fixed"; }

 private:
  localization::OdometryOnly odo_;
  localization::Health health_;
};

TEST(ControlLoop, SlowsDownWhileTheEstimateIsNotTrustworthy) {
  double top_speed[3] = {0.0, 0.0, 0.0};
  RunSummary summaries[3];
  for (int c = 0; c < 3; ++c) {
    Fixture f;
    f.options.speed_scales = {0.5, 0.2};
    localization::LocalizationRunner runner(
        std::make_unique<FixedConfidence>(geometry::Pose2{1.0, 2.0, 0.0},
                                          static_cast<localization::Confidence>(c)),
        localization::RunMode::kSynchronous);
    LoopWiring w = f.wiring();
    w.localization = &runner;
    ControlLoop loop(w, f.control, f.sonar, f.options);
    summaries[c] = loop.run();
    // After the scale has settled (it changes at speed_scale_rate, 1/s).
    for (std::size_t i = 20; i < f.robot.commands.size(); ++i) {
      top_speed[c] = std::max(top_speed[c], f.robot.commands[i].v);
    }
  }
  EXPECT_EQ(summaries[0].outcome, RunOutcome::kGoalReached) << toHuman(summaries[0]);
  EXPECT_NEAR(top_speed[1], 0.5 * top_speed[0], 0.02);
  EXPECT_NEAR(top_speed[2], 0.2 * top_speed[0], 0.02);
  EXPECT_EQ(summaries[0].confidence, "localized");
  EXPECT_DOUBLE_EQ(summaries[0].uncertain_s, 0.0);
  EXPECT_EQ(summaries[1].confidence, "uncertain");
  EXPECT_GT(summaries[1].uncertain_s, 1.0);
  EXPECT_GT(summaries[1].not_localized_m, 1.0);
  EXPECT_EQ(summaries[2].confidence, "lost");
  EXPECT_GT(summaries[2].lost_s, 1.0);
}

TEST(ControlLoop, AnOverrunIsCountedAndTheScheduleRebased) {
  Fixture f;
  f.robot.slow_cycle = 5;  // the 5th cycle (t = 0.4) takes 0.25 s: 2.5 periods
  f.robot.slow_seconds = 0.25;
  ControlLoop loop(f.wiring(), f.control, f.sonar, f.options);
  const RunSummary s = loop.run();
  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached);
  EXPECT_EQ(s.loop.overruns, 1u);
  // The missed slots (0.5, 0.6) are skipped, not run back to back: the next wake is 0.7, and
  // every later one stays on the 0.1 s grid.
  ASSERT_GT(f.robot.reads.size(), 8u);
  EXPECT_NEAR(f.robot.reads[4], 0.4, 1e-9);
  EXPECT_NEAR(f.robot.reads[5], 0.7, 1e-9);
  EXPECT_NEAR(f.robot.reads[6], 0.8, 1e-9);
}

TEST(ControlLoop, ALostLinkStopsTheRobotThenTheRunResumes) {
  Fixture f;
  f.robot.fail_from = 2.0;
  f.robot.fail_until = 3.0;
  ControlLoop loop(f.wiring(), f.control, f.sonar, f.options);
  const RunSummary s = loop.run();
  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached) << toHuman(s);
  bool saw_fault = false;
  for (std::size_t i = 0; i < f.robot.commands.size(); ++i) {
    const double t = f.robot.command_times[i];
    if (t >= 2.0 && t < 3.0) {
      saw_fault = true;
      EXPECT_DOUBLE_EQ(f.robot.commands[i].v, 0.0) << "moving on stale data at t = " << t;
    }
  }
  EXPECT_TRUE(saw_fault);
}

TEST(ControlLoop, ALinkLostForLongerThanTheTimeoutFails) {
  Fixture f;
  f.robot.fail_from = 2.0;
  f.options.link_timeout_s = 0.5;
  ControlLoop loop(f.wiring(), f.control, f.sonar, f.options);
  const RunSummary s = loop.run();
  EXPECT_EQ(s.outcome, RunOutcome::kFault);
  EXPECT_EQ(s.fault, "link");
  EXPECT_DOUBLE_EQ(f.robot.commands.back().v, 0.0);
  EXPECT_LT(f.robot.reads.back(), 2.0 + 0.5 + 0.2);
}

TEST(ControlLoop, AStopRequestStopsTheRobot) {
  Fixture f;
  f.stop.store(true);
  ControlLoop loop(f.wiring(), f.control, f.sonar, f.options);
  const RunSummary s = loop.run();
  EXPECT_EQ(s.outcome, RunOutcome::kStopped);
  ASSERT_FALSE(f.robot.commands.empty());
  EXPECT_DOUBLE_EQ(f.robot.commands.back().v, 0.0);
}

TEST(ControlLoop, ABumperStopsTheRun) {
  Fixture f;
  f.robot.bump_at = 1.0;
  ControlLoop loop(f.wiring(), f.control, f.sonar, f.options);
  const RunSummary s = loop.run();
  EXPECT_EQ(s.outcome, RunOutcome::kFault);
  EXPECT_EQ(s.fault, "bumper");
  EXPECT_DOUBLE_EQ(f.robot.commands.back().v, 0.0);
}

TEST(ControlLoop, NoProgressIsAFailure) {
  Fixture f;
  f.robot.frozen = true;
  f.options.no_progress_timeout_s = 2.0;
  ControlLoop loop(f.wiring(), f.control, f.sonar, f.options);
  const RunSummary s = loop.run();
  EXPECT_EQ(s.outcome, RunOutcome::kNoProgress);
  EXPECT_NEAR(s.duration_s, 2.0, 0.25);
  EXPECT_DOUBLE_EQ(f.robot.commands.back().v, 0.0);
}

TEST(ControlLoop, PublishesEveryCycleOnTheLoopClock) {
  Fixture f;
  telemetry::MemoryPublisher publisher;
  RunSummary s;
  {
    telemetry::TelemetryWorker worker(publisher, {4096, {}});
    LoopWiring w = f.wiring();
    w.telemetry = &worker;
    s = ControlLoop(w, f.control, f.sonar, f.options).run();
    ASSERT_TRUE(worker.flush(10.0));
  }
  const auto states = publisher.decoded<p3dx::state_t>(telemetry::kStateChannel);
  ASSERT_EQ(states.size(), s.loop.cycles);
  for (std::size_t i = 1; i < states.size(); ++i) {
    EXPECT_EQ(states[i].utime - states[i - 1].utime, 100000) << i;  // 10 Hz
  }
  EXPECT_EQ(publisher.count(telemetry::kSonarChannel), s.loop.cycles);
  const auto status = publisher.decoded<p3dx::status_t>(telemetry::kStatusChannel);
  ASSERT_GE(status.size(), static_cast<std::size_t>(s.duration_s));  // >= 1 Hz
  EXPECT_EQ(status.back().mode, p3dx::status_t::MODE_DONE);
  EXPECT_EQ(status.back().cycles, static_cast<std::int64_t>(s.loop.cycles));
}

TEST(ControlLoop, AStalledPublisherNeverStallsTheLoop) {
  Fixture plain;
  const RunSummary reference = ControlLoop(plain.wiring(), plain.control, plain.sonar).run();

  Fixture f;
  test_support::BlockingPublisher publisher;  // a subscriber that stopped reading
  telemetry::TelemetryWorker worker(publisher, {8, {}});
  LoopWiring w = f.wiring();
  w.telemetry = &worker;
  const RunSummary s = ControlLoop(w, f.control, f.sonar, f.options).run();  // returns at all
  EXPECT_EQ(s.outcome, RunOutcome::kGoalReached);
  EXPECT_GT(s.telemetry_dropped, 0u);
  EXPECT_EQ(s.loop.cycles, reference.loop.cycles);  // the same run as without telemetry
  EXPECT_DOUBLE_EQ(s.final_pose_error_m, reference.final_pose_error_m);
  publisher.release();
  worker.stop();
}

}  // namespace
}  // namespace p3dx::daemon
