// p3dxd as a service over real LCM (udpm) in a private network namespace: p3dxd and p3cmd as
// subprocesses, in real time on the simulated fifth floor, the test listening to the robots'
// state and replies. What is checked is what an operator relies on: a signed goal is driven,
// every other command (unsigned, wrong key, replayed, another robot's) leaves the robot still,
// stop/pause/resume/cancel do what they say, a mission sent at run time is driven, set_pose
// moves the estimate, and three named robots each obey only their own commands.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "p3dx/telemetry/lcm_subscriber.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/robot_channels.hpp"
#include "support/subprocess.hpp"

namespace {

using p3dx::test_support::runMerged;

const std::string kSource = P3DX_SOURCE_DIR;
const std::string kBin = P3DX_BINARY_DIR;
const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0";

// Unique to the outer test process (the namespace's half inherits it), so that two runs of
// this test at once never share keys or logs.
std::string tmp(const std::string& name) {
  const char* tag = std::getenv("P3DX_SERVICE_TEST_TAG");
  const std::string id = tag != nullptr ? tag : std::to_string(getpid());
  return testing::TempDir() + "/p3dx_service_" + id + "_" + name;
}

// A p3dxd of the service config, in real time, stopped (SIGTERM) at the end of the test.
class Daemon {
 public:
  Daemon(const std::string& name, const std::vector<std::string>& sets) {
    log_ = tmp("daemon_" + name + ".log");
    std::vector<std::string> args = {kBin + "/apps/p3dxd/p3dxd",
                                     "--config",
                                     kSource + "/config/service.yaml",
                                     "--set",
                                     "robot.name=" + name,
                                     "--set",
                                     "control.v_ref=0.5"};
    for (const std::string& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Daemon() { stop(); }
  // SIGTERM; the exit status.
  int stop() {
    if (pid_ <= 0) return status_;
    kill(pid_, SIGTERM);
    int st = 0;
    waitpid(pid_, &st, 0);
    pid_ = -1;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return status_;
  }
  std::string log() const { return p3dx::test_support::readText(log_); }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  std::string log_;
};

// The latest pose (and speed) of each robot, from NAME_STATE; the replies; every command packet.
class Listener {
 public:
  Listener() : lcm_(kUrl) {
    EXPECT_TRUE(lcm_.good());
    states_ = std::make_unique<p3dx::telemetry::LcmSubscription>(
        lcm_, ".*_STATE",
        [this](const std::string& ch, const void* d, std::size_t n, std::int64_t) {
          p3dx::state_t s{};
          if (!p3dx::telemetry::decode(d, n, s)) return;
          const std::lock_guard<std::mutex> lock(mutex_);
          state_[ch] = s;
          ++count_[ch];
        });
    commands_ = std::make_unique<p3dx::telemetry::LcmSubscription>(
        lcm_, ".*_COMMAND",
        [this](const std::string& ch, const void* d, std::size_t n, std::int64_t) {
          const std::lock_guard<std::mutex> lock(mutex_);
          last_command_[ch].assign(static_cast<const std::uint8_t*>(d),
                                   static_cast<const std::uint8_t*>(d) + n);
        });
    replies_ = std::make_unique<p3dx::telemetry::LcmSubscription>(
        lcm_, ".*_REPLY", [this](const std::string&, const void* d, std::size_t n, std::int64_t) {
          p3dx::reply_t r{};
          if (!p3dx::telemetry::decode(d, n, r)) return;
          const std::lock_guard<std::mutex> lock(mutex_);
          replies_seen_.push_back(r);
        });
    thread_ = std::thread([this] {
      while (!done_.load()) lcm_.handleTimeout(20);
    });
  }
  ~Listener() {
    done_.store(true);
    thread_.join();
  }
  std::optional<p3dx::state_t> state(const std::string& robot) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = state_.find(p3dx::telemetry::robotChannel(robot, "STATE"));
    if (it == state_.end()) return std::nullopt;
    return it->second;
  }
  // Waits until @p robot publishes state (its daemon is up and idle).
  bool waitForState(const std::string& robot, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (state(robot)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  std::vector<std::uint8_t> lastCommand(const std::string& robot) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return last_command_[p3dx::telemetry::commandChannel(robot)];
  }
  std::vector<p3dx::reply_t> replies() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return replies_seen_;
  }
  lcm::LCM& lcm() { return lcm_; }

 private:
  lcm::LCM lcm_;
  std::mutex mutex_;
  std::map<std::string, p3dx::state_t> state_;
  std::map<std::string, int> count_;
  std::map<std::string, std::vector<std::uint8_t>> last_command_;
  std::vector<p3dx::reply_t> replies_seen_;
  std::unique_ptr<p3dx::telemetry::LcmSubscription> states_, commands_, replies_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

p3dx::test_support::CommandResult p3cmd(const std::string& args) {
  return runMerged(kBin + "/apps/p3cmd/p3cmd --url '" + kUrl + "' " + args);
}

double distance(const p3dx::state_t& a, double x, double y) {
  return std::hypot(a.pose_x - x, a.pose_y - y);
}

// Keys: the operator's (listed) and a stranger's (not).
struct Keys {
  Keys() {
    std::remove(op.c_str());
    std::remove((op + ".pub").c_str());
    std::remove(stranger.c_str());
    std::remove((stranger + ".pub").c_str());
    EXPECT_EQ(p3cmd("keygen " + op).status, 0);
    EXPECT_EQ(p3cmd("keygen " + stranger).status, 0);
  }
  std::string op = tmp("operator"), stranger = tmp("stranger");
  std::string keysSet() const { return "commands.keys=[" + op + ".pub]"; }
};

constexpr double kStartX = 10.5, kStartY = 9.0;  // config/service.yaml's initial_pose

TEST(ServiceInNetns, OnlySignedFreshCommandsForThisRobotMoveIt) {
  if (std::getenv("P3DX_IN_NETNS") == nullptr) GTEST_SKIP() << "runs only inside the namespace";
  const Keys keys;
  Listener net;
  Daemon d("p3dx", {keys.keysSet()});
  ASSERT_TRUE(net.waitForState("p3dx", 20.0)) << d.log();

  // Refused: unsigned, signed by a stranger, addressed to another robot.
  auto r = p3cmd("goto 10.5 7.5");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("rejected: unsigned"), std::string::npos) << r.out;
  r = p3cmd("--key " + keys.stranger + " goto 10.5 7.5");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("rejected: unknown key"), std::string::npos) << r.out;
  r = p3cmd("--robot other --timeout 1 --key " + keys.op + " goto 10.5 7.5");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("no answer"), std::string::npos) << r.out;
  // Invalid goals: the planner's reason.
  r = p3cmd("--key " + keys.op + " goto 10.5 60");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("outside the map"), std::string::npos) << r.out;

  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::optional<p3dx::state_t> s = net.state("p3dx");
  ASSERT_TRUE(s);
  EXPECT_LT(distance(*s, kStartX, kStartY), 0.1) << "a refused command moved the robot";

  // A signed goto, driven to the goal.
  r = p3cmd("--key " + keys.op + " --wait goto 10.5 7.5");
  EXPECT_EQ(r.status, 0) << r.out << d.log();
  EXPECT_NE(r.out.find("accepted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("done: goal_reached"), std::string::npos) << r.out;
  s = net.state("p3dx");
  ASSERT_TRUE(s);
  EXPECT_LT(distance(*s, 10.5, 7.5), 0.2);

  // The same packet again (a replay of a captured command): rejected, the robot stays.
  const std::vector<std::uint8_t> captured = net.lastCommand("p3dx");
  ASSERT_FALSE(captured.empty());
  const std::size_t replies_before = net.replies().size();
  // Move it first so a replayed goto would show: a short signed goto back.
  ASSERT_EQ(p3cmd("--key " + keys.op + " --wait goto 10.5 8.3").status, 0);
  net.lcm().publish(p3dx::telemetry::commandChannel("p3dx"), captured.data(),
                    static_cast<unsigned>(captured.size()));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  bool replay_rejected = false;
  for (const p3dx::reply_t& rep : net.replies()) {
    if (rep.result == p3dx::reply_t::REJECTED && rep.reason.find("replayed") == 0) {
      replay_rejected = true;
    }
  }
  EXPECT_TRUE(replay_rejected);
  EXPECT_GT(net.replies().size(), replies_before);
  s = net.state("p3dx");
  ASSERT_TRUE(s);
  EXPECT_LT(distance(*s, 10.5, 8.3), 0.2) << "the replayed goto moved the robot";
  EXPECT_EQ(d.stop(), 0) << d.log();
}

TEST(ServiceInNetns, StopPauseResumeCancelMissionAndSetPose) {
  if (std::getenv("P3DX_IN_NETNS") == nullptr) GTEST_SKIP() << "runs only inside the namespace";
  const Keys keys;
  Listener net;
  // Odometry only, so that set_pose is seen exactly in the pose.
  Daemon d("p3dx", {keys.keysSet(), "localization.mode=odometry", "sim.odometry_error=none"});
  ASSERT_TRUE(net.waitForState("p3dx", 20.0)) << d.log();
  const std::string key = "--key " + keys.op + " ";

  // Stop (unsigned) ends a running goal: the robot stands, the goal's answer is failed.
  ASSERT_EQ(p3cmd(key + "goto 10.5 5.5").status, 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  auto r = p3cmd("stop --reason test");
  EXPECT_EQ(r.status, 0) << r.out;
  // The simulated P3-DX decelerates at its acceleration limit: standing within 2.5 s.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  std::optional<p3dx::state_t> s = net.state("p3dx");
  ASSERT_TRUE(s);
  EXPECT_LT(std::abs(s->v_meas), 0.02) << "still moving after stop";
  const double stopped_y = s->pose_y;
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_NEAR(net.state("p3dx")->pose_y, stopped_y, 0.02);

  // Pause holds it, resume goes on to the goal.
  ASSERT_EQ(p3cmd(key + "goto 10.5 6.5").status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(p3cmd(key + "pause").status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const double paused_y = net.state("p3dx")->pose_y;
  std::this_thread::sleep_for(std::chrono::seconds(2));
  s = net.state("p3dx");
  EXPECT_NEAR(s->pose_y, paused_y, 0.02) << "moved while paused";
  EXPECT_EQ(p3cmd(key + "resume").status, 0);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (distance(*net.state("p3dx"), 10.5, 6.5) > 0.2 &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  EXPECT_LT(distance(*net.state("p3dx"), 10.5, 6.5), 0.2) << d.log();

  // Cancel: the goal ends, the robot stands.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(p3cmd(key + "goto 12.5 5.5").status, 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_EQ(p3cmd(key + "cancel").status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  EXPECT_LT(std::abs(net.state("p3dx")->v_meas), 0.02);
  EXPECT_EQ(p3cmd(key + "cancel").status, 1);  // nothing left to cancel

  // A mission sent at run time, driven to its end.
  const std::string mission = tmp("mission.txt");
  std::ofstream(mission) << "10.5 5.5\n12.0 5.5\n";
  r = p3cmd(key + "--wait mission " + mission);
  EXPECT_EQ(r.status, 0) << r.out << d.log();
  EXPECT_NE(r.out.find("done: goal_reached"), std::string::npos) << r.out;
  EXPECT_LT(distance(*net.state("p3dx"), 12.0, 5.5), 0.2);

  // set_pose: "the robot is here" moves the estimate. The mission ends within the goal
  // tolerance while the robot still rolls to a stop; wait until it stands, so that the
  // pose after set_pose is the one given and not that plus the last centimetres rolled.
  const auto standing_by = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while ((std::abs(net.state("p3dx")->v_meas) > 0.002 ||
          std::abs(net.state("p3dx")->omega_meas) > 0.005) &&
         std::chrono::steady_clock::now() < standing_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(p3cmd(key + "pose 20 5.5 0").status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_LT(distance(*net.state("p3dx"), 20.0, 5.5), 0.05);
  EXPECT_EQ(p3cmd("pose 20 5.5 0").status, 1);  // unsigned: refused

  EXPECT_EQ(d.stop(), 0) << d.log();
  const std::string log = d.log();
  EXPECT_NE(log.find("mission 1: goto"), std::string::npos) << log;
  EXPECT_NE(log.find("progress "), std::string::npos) << log;  // every 5 s while tracking
}

TEST(ServiceInNetns, ThreeNamedRobotsEachObeyOnlyTheirOwnCommands) {
  if (std::getenv("P3DX_IN_NETNS") == nullptr) GTEST_SKIP() << "runs only inside the namespace";
  const Keys keys;
  Listener net;
  Daemon a("alpha", {keys.keysSet(), "localization.mode=odometry"});
  Daemon b("bravo", {keys.keysSet(), "localization.mode=odometry"});
  Daemon c("charlie", {keys.keysSet(), "localization.mode=odometry"});
  for (const char* name : {"alpha", "bravo", "charlie"}) {
    ASSERT_TRUE(net.waitForState(name, 20.0)) << name;
  }
  const auto r = p3cmd("--robot bravo --key " + keys.op + " --wait goto 10.5 7.5");
  EXPECT_EQ(r.status, 0) << r.out << b.log();
  EXPECT_LT(distance(*net.state("bravo"), 10.5, 7.5), 0.2);
  EXPECT_LT(distance(*net.state("alpha"), kStartX, kStartY), 0.05);
  EXPECT_LT(distance(*net.state("charlie"), kStartX, kStartY), 0.05);
  EXPECT_EQ(p3cmd("--robot alpha stop").status, 0);  // answered by alpha alone
}

TEST(Service, InAPrivateNetworkNamespace) {
  if (std::getenv("P3DX_IN_NETNS") != nullptr) GTEST_SKIP() << "the outer half";
  if (std::system("unshare -n true 2>/dev/null") != 0) {
    GTEST_SKIP() << "unshare -n is not permitted here; this test never sends outside one";
  }
  char self[4096] = {};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof self - 1), 0);
  const std::string out_path = tmp("netns.out");
  const std::string cmd =
      "unshare -n sh -c 'set -e; ip link set lo up; ip link set lo multicast on; "
      "ip route add 224.0.0.0/4 dev lo; P3DX_IN_NETNS=1 P3DX_SERVICE_TEST_TAG=" +
      std::to_string(getpid()) + " \"" + std::string(self) +
      "\" --gtest_filter=ServiceInNetns.*' > " + out_path + " 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string out = p3dx::test_support::readText(out_path);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("[  PASSED  ] 3 tests"), std::string::npos) << out;
}

}  // namespace
