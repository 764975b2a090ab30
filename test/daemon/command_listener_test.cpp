// P3DX_COMMAND: the command listener on its own, then the daemon in fast simulation, all
// in-process over memq:// (publisher and listener share one lcm::LCM instance).
#include "p3dx/daemon/command_listener.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "p3dx/daemon/config.hpp"
#include "p3dx/daemon/control_loop.hpp"
#include "p3dx/daemon/daemon.hpp"
#include "p3dx/robot/clock.hpp"
#include "p3dx/robot/robot_interface.hpp"
#include "p3dx/telemetry/lcm_subscriber.hpp"
#include "p3dx/telemetry/memory_publisher.hpp"
#include "p3dx/telemetry/message_json.hpp"
#include "support/fake_robot.hpp"

namespace p3dx::daemon {
namespace {

const std::string kSource = P3DX_SOURCE_DIR;

void sendCommand(lcm::LCM& lcm, std::int8_t code, const std::string& reason) {
  p3dx::command_t cmd{};
  cmd.utime = 1;
  cmd.robot = "p3dx";
  cmd.command = code;
  cmd.reason = reason;
  const std::vector<std::uint8_t> bytes = telemetry::encode(cmd);
  ASSERT_FALSE(bytes.empty());
  ASSERT_EQ(
      lcm.publish(telemetry::kCommandChannel, bytes.data(), static_cast<unsigned>(bytes.size())),
      0);
}

TEST(CommandListener, DispatchesEachCommandAndCountsTheRest) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  int plans = 0;
  std::vector<std::string> stops;
  CommandHandlers h;
  h.publish_plan = [&plans] { ++plans; };
  h.stop = [&stops](const std::string& reason) { stops.push_back(reason); };
  CommandListener listener(lcm, h);

  sendCommand(lcm, p3dx::command_t::CMD_PUBLISH_PLAN, "");
  sendCommand(lcm, p3dx::command_t::CMD_STOP, "operator");
  sendCommand(lcm, 99, "no such command");
  const std::uint8_t junk[3] = {1, 2, 3};
  lcm.publish(telemetry::kCommandChannel, junk, sizeof junk);
  lcm.publish("P3DX_COMMANDS", junk, sizeof junk);  // another channel: not ours

  listener.start();
  listener.stop();  // joins, then handles whatever the thread had not handled yet

  EXPECT_EQ(plans, 1);
  ASSERT_EQ(stops.size(), 1u);
  EXPECT_EQ(stops[0], "operator");
  EXPECT_EQ(listener.lastStopReason(), "operator");
  const CommandStats s = listener.stats();
  EXPECT_EQ(s.received, 4u);
  EXPECT_EQ(s.plan_requests, 1u);
  EXPECT_EQ(s.stop_requests, 1u);
  EXPECT_EQ(s.unknown, 1u);
  EXPECT_EQ(s.malformed, 1u);

  // After stop() nothing is handled any more.
  sendCommand(lcm, p3dx::command_t::CMD_PUBLISH_PLAN, "");
  EXPECT_EQ(listener.handlePending(), 0);
  EXPECT_EQ(plans, 1);
}

TEST(CommandListener, HandlePendingRunsOnTheCallerBeforeStart) {
  lcm::LCM lcm("memq://");
  int plans = 0;
  CommandHandlers h;
  h.publish_plan = [&plans] { ++plans; };
  CommandListenerOptions o;
  o.plan_min_interval_s = 0.0;
  CommandListener listener(lcm, h, o);
  sendCommand(lcm, p3dx::command_t::CMD_PUBLISH_PLAN, "");
  sendCommand(lcm, p3dx::command_t::CMD_PUBLISH_PLAN, "");
  EXPECT_EQ(listener.handlePending(), 2);
  EXPECT_EQ(plans, 2);
  EXPECT_EQ(listener.handlePending(), 0);
}

// One datagram used to kill the daemon: a command_t whose string length is 0 made the
// generated decode throw through LCM's C dispatch. It is counted as malformed and the
// listener goes on to obey the next command.
TEST(CommandListener, SurvivesACommandWithAZeroStringLength) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  std::vector<std::string> stops;
  CommandHandlers h;
  h.stop = [&stops](const std::string& reason) { stops.push_back(reason); };
  CommandListener listener(lcm, h);

  p3dx::command_t cmd{};
  cmd.command = p3dx::command_t::CMD_STOP;
  cmd.reason = "x";
  std::vector<std::uint8_t> bytes = telemetry::encode(cmd);
  ASSERT_GE(bytes.size(), 21u);
  for (const std::uint8_t len_byte : {0x00, 0xFF}) {  // length 0, then -1
    for (int k = 17; k < 21; ++k) bytes[k] = len_byte;
    lcm.publish(telemetry::kCommandChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
  }
  sendCommand(lcm, p3dx::command_t::CMD_STOP, "after the bad ones");
  EXPECT_EQ(listener.handlePending(), 3);
  EXPECT_EQ(listener.stats().malformed, 2u);
  ASSERT_EQ(stops.size(), 1u);
  EXPECT_EQ(stops[0], "after the bad ones");
}

// A flood of plan requests (each answered by a plan of up to hundreds of KB) is cut to one
// per interval; the rest are counted.
TEST(CommandListener, PlanRequestsAreRateLimited) {
  lcm::LCM lcm("memq://");
  int plans = 0;
  CommandHandlers h;
  h.publish_plan = [&plans] { ++plans; };
  CommandListenerOptions o;
  o.plan_min_interval_s = 60.0;
  CommandListener listener(lcm, h, o);
  for (int i = 0; i < 50; ++i) sendCommand(lcm, p3dx::command_t::CMD_PUBLISH_PLAN, "");
  EXPECT_EQ(listener.handlePending(), 50);
  EXPECT_EQ(plans, 1);
  EXPECT_EQ(listener.stats().plan_requests, 1u);
  EXPECT_EQ(listener.stats().rate_limited, 49u);
}

TEST(CommandListener, RejectsABadPollTimeout) {
  lcm::LCM lcm("memq://");
  CommandListenerOptions o;
  o.poll_timeout_ms = 0;
  EXPECT_THROW(CommandListener(lcm, {}, o), std::invalid_argument);
}

TEST(CommandMessage, P3spyTablesDecodeIt) {
  p3dx::command_t cmd{};
  cmd.utime = 42;
  cmd.command = p3dx::command_t::CMD_STOP;
  cmd.reason = "test";
  const std::vector<std::uint8_t> bytes = telemetry::encode(cmd);
  ASSERT_STREQ(telemetry::p3dxTypeName(bytes.data(), bytes.size()), "p3dx.command_t");
  telemetry::DecodedMessage m;
  ASSERT_TRUE(telemetry::decodeFields(bytes.data(), bytes.size(), m));
  EXPECT_EQ(telemetry::fieldsToJson(m.fields),
            R"({"utime":42,"robot":"","command":2,"reason":"test","seq":0,"n":0,"x":[],"y":[],)"
            R"("theta":[],"std_xy":0,"std_theta":0,"key_id":[0,0,0,0,0,0,0,0],"sig_len":0})");
}

TEST(ControlLoopCommands, AStopMidRunStopsTheRobotOnTheNextCycle) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  std::atomic<bool> command_stop{false};
  CommandHandlers h;
  h.stop = [&command_stop](const std::string&) { command_stop.store(true); };
  CommandListener listener(lcm, h);
  listener.start();

  // At its 20th read the robot sends CMD_STOP and waits until the listener has handled it: the
  // stop lands mid-run at a known cycle.
  test::TestClock clock;
  test::FakeRobot robot(clock);
  robot.on_read = [&lcm, &command_stop](std::size_t read) {
    if (read != 20) return;
    sendCommand(lcm, p3dx::command_t::CMD_STOP, "mid-run");
    // Bounded wait (no timing assertion: the test fails on the outcome if it never came).
    for (int i = 0; i < 5000 && !command_stop.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  trajectory::Trajectory reference;  // 10 m along +x at 0.3 m/s
  for (int i = 0; i <= 333; ++i) {
    trajectory::Sample s;
    s.t = 0.1 * i;
    s.x = 0.03 * i;
    s.v = 0.3;
    s.s = s.x;
    reference.push_back(s);
  }
  LoopWiring w;
  w.robot = &robot;
  w.clock = &clock;
  w.reference = &reference;
  w.goal = {reference.back().x, 0.0};
  w.command_stop = &command_stop;
  ControlLoop loop(w, ControlConfig{}, SonarConfig{});
  const RunSummary s = loop.run();
  listener.stop();

  EXPECT_EQ(s.outcome, RunOutcome::kStopped) << toHuman(s);
  EXPECT_EQ(s.fault, "stop requested by command");
  EXPECT_EQ(listener.stats().stop_requests, 1u);
  // 20 cycles driven (the 20th still commands motion), then the stop: v = 0, omega = 0.
  ASSERT_EQ(robot.reads.size(), 20u);
  ASSERT_EQ(robot.commands.size(), 21u);
  EXPECT_GT(robot.commands[19].v, 0.0);
  EXPECT_EQ(robot.commands.back().v, 0.0);
  EXPECT_EQ(robot.commands.back().omega, 0.0);
}

// The corridor mission (17 m) in simulated time, telemetry on a memq:// URL.
DaemonConfig corridorConfig(bool telemetry_enabled) {
  const std::string text =
      "map: " + kSource + "/maps/corridor_test.yaml\n" + "waypoints: " + kSource +
      "/maps/corridor_test_mission.txt\n" + "localization: {mode: odometry}\n" +
      "telemetry: {enabled: " + (telemetry_enabled ? "true" : "false") + ", lcm_url: 'memq://'}\n";
  return parseConfig(text, kSource);
}

// Records everything and, on the Nth P3DX_STATE, sends a command (the worker's thread).
class HookPublisher final : public telemetry::Publisher {
 public:
  HookPublisher(lcm::LCM& lcm, std::size_t at_state, std::int8_t code)
      : lcm_(lcm), at_state_(at_state), code_(code) {}
  bool publish(const std::string& channel, const void* data, std::size_t size) override {
    if (channel == telemetry::kStateChannel && ++states_ == at_state_) {
      sendCommand(lcm_, code_, "hook");
    }
    return memory.publish(channel, data, size);
  }
  telemetry::MemoryPublisher memory;

 private:
  lcm::LCM& lcm_;
  std::size_t at_state_;
  std::int8_t code_;
  std::size_t states_ = 0;
};

TEST(DaemonCommands, PublishPlanMidRunYieldsASecondPlan) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  HookPublisher publisher(lcm, 20, p3dx::command_t::CMD_PUBLISH_PLAN);
  RunOptions options;
  options.fast = true;
  options.publisher = &publisher;
  options.command_lcm = &lcm;
  const RunSummary s = runDaemon(corridorConfig(true), options);
  EXPECT_TRUE(s.goal_reached) << toHuman(s);

  const auto plans = publisher.memory.decoded<p3dx::plan_t>(telemetry::kPlanChannel);
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_GT(plans[0].n, 1);
  EXPECT_EQ(plans[1].n, plans[0].n);
  EXPECT_EQ(plans[1].x, plans[0].x);
  EXPECT_EQ(plans[1].waypoint_x, plans[0].waypoint_x);
  EXPECT_EQ(plans[1].utime, plans[0].utime);  // fast mode: the start stamp
}

TEST(DaemonCommands, StopEndsTheRunWithTheRobotStopped) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  telemetry::MemoryPublisher publisher;
  RunOptions options;
  options.fast = true;
  options.publisher = &publisher;
  options.command_lcm = &lcm;
  // memq:// drops a message nobody subscribes to; with this subscriber it waits in the queue and
  // the daemon's listener (subscribed by then) handles it before the loop starts.
  telemetry::LcmRecorder sent(lcm, telemetry::kCommandChannel);
  sendCommand(lcm, p3dx::command_t::CMD_STOP, "operator says stop");
  const RunSummary s = runDaemon(corridorConfig(true), options);

  EXPECT_EQ(s.outcome, RunOutcome::kStopped) << toHuman(s);
  EXPECT_FALSE(s.goal_reached);
  EXPECT_EQ(s.fault, "stop requested by command: operator says stop");
  EXPECT_LT(s.progress, 0.5);
  const auto status = publisher.decoded<p3dx::status_t>(telemetry::kStatusChannel);
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(status.back().mode, p3dx::status_t::MODE_STOPPED);
  // Handled before the loop started: the loop stopped the robot on its first cycle.
  EXPECT_EQ(s.loop.cycles, 0u);
  EXPECT_EQ(s.distance_m, 0.0);
  EXPECT_EQ(publisher.count(telemetry::kStateChannel), 0u);
}

TEST(DaemonCommands, NoListenerWhenTelemetryIsDisabled) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  telemetry::MemoryPublisher publisher;
  RunOptions options;
  options.fast = true;
  options.publisher = &publisher;
  options.command_lcm = &lcm;
  telemetry::LcmRecorder sent(lcm, telemetry::kCommandChannel);  // see the test above
  sendCommand(lcm, p3dx::command_t::CMD_STOP, "ignored");
  const RunSummary s = runDaemon(corridorConfig(false), options);
  EXPECT_TRUE(s.goal_reached) << toHuman(s);
  EXPECT_EQ(publisher.count(telemetry::kPlanChannel), 1u);
}

}  // namespace
}  // namespace p3dx::daemon
