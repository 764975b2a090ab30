// p3dxd as a subprocess: every kind of invalid configuration is refused with a message naming
// the key and the value and a non-zero exit status; a short fast run exits 0 and writes its
// JSON summary.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/subprocess.hpp"

namespace {

const std::string kSource = P3DX_SOURCE_DIR;
const std::string kBinary = std::string(P3DX_BINARY_DIR) + "/apps/p3dxd/p3dxd";

using Result = p3dx::test_support::CommandResult;

// stdout and stderr together in `out`.
Result run(const std::string& args) {
  return p3dx::test_support::runMerged(kBinary + " " + args);
}

std::string writeConfig(const std::string& name, const std::string& extra) {
  const std::string path = testing::TempDir() + "/p3dxd_cli_" + name + ".yaml";
  std::ofstream out(path);
  out << "map: " << kSource << "/maps/corridor_test.yaml\n"
      << "waypoints: " << kSource << "/maps/corridor_test_mission.txt\n"
      << "telemetry: {enabled: false}\n"
      << "localization: {mode: odometry}\n"
      << extra;
  return path;
}

struct Case {
  std::string name;
  std::string extra;     // appended to the config file
  std::string args;      // extra command line
  std::string expected;  // substring of the output
};

TEST(P3dxdCli, InvalidConfigurationsAreNamedAndFail) {
  const std::vector<Case> cases = {
      {"rate", "control: {rate_hz: 500}\n", "", "control.rate_hz: 500 is out of range [1, 100]"},
      {"unknown", "control: {speed: 1}\n", "", "control.speed: unknown key"},
      {"toplevel", "colour: red\n", "", "colour: unknown key"},
      {"type", "sim: {seed: abc}\n", "", "sim.seed: 'abc' is not an integer"},
      {"enum", "driver: can\n", "", "driver: 'can' is not one of sim|serial|tcp"},
      {"bool", "sim: {realtime: sometimes}\n", "", "sim.realtime: 'sometimes' is not a boolean"},
      {"list", "initial_pose: [1]\n", "", "initial_pose: [1] is not a list of 3 numbers"},
      {"nested", "sonar: {level1_v_factor: 2}\n", "",
       "sonar.level1_v_factor: 2 is out of range [0, 1]"},
      {"duplicate", "sonar: {gain: 1}\nsonar: {gain: 2}\n", "", "sonar: duplicate key"},
      {"obstacle", "sim: {obstacles: [{at: [1, 1], radius: 0.2, size: 2}]}\n", "",
       "sim.obstacles[0].size: unknown key"},
      {"set", "", "--set control.v_ref=9", "control.v_ref: 9 is out of range"},
      {"setunknown", "", "--set control.nope=1", "control.nope: unknown key"},
      {"setsyntax", "", "--set control.v_ref", "expected key.path=value"},
      {"map", "", "--map /nonexistent/map.yaml", "map: '/nonexistent/map.yaml' is not a readable"},
      {"fastserial", "driver: serial\n", "--fast", "--fast: simulated time needs driver: sim"},
  };
  for (const auto& c : cases) {
    const Result r = run("--config " + writeConfig(c.name, c.extra) + " " + c.args);
    EXPECT_NE(r.status, 0) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos)
        << c.name << ": expected '" << c.expected << "' in: " << r.out;
  }
}

TEST(P3dxdCli, VersionHelpAndUsageErrors) {
  Result r = run("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("p3dxd ", 0), 0u) << r.out;
  EXPECT_EQ(run("--help").status, 0);
  r = run("--bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out.rfind("p3dxd: ", 0), 0u) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;  // one line
  EXPECT_EQ(run("--config " + writeConfig("serve_once", "") + " --serve --once").status, 2);
}

TEST(ProgramConventions, EveryProgramHasVersionAndAOneLineUsageError) {
  for (const std::string program : {"p3plan", "p3dxd", "p3spy", "p3report", "p3dx-emu", "p3cmd"}) {
    const std::string bin = std::string(P3DX_BINARY_DIR) + "/apps/" + program + "/" + program;
    Result r = p3dx::test_support::runMerged(bin + " --version");
    EXPECT_EQ(r.status, 0) << program << ": " << r.out;
    EXPECT_EQ(r.out.rfind(program + " ", 0), 0u) << program << ": " << r.out;
    EXPECT_EQ(p3dx::test_support::runMerged(bin + " --help").status, 0) << program;
    r = p3dx::test_support::runMerged(bin + " --no-such-option");
    EXPECT_EQ(r.status, 2) << program << ": " << r.out;
    EXPECT_EQ(r.out.rfind(program + ": ", 0), 0u) << program << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << program << ": " << r.out;
  }
}

TEST(P3dxdCli, CheckValidatesWithoutARobot) {
  // A serial port that does not exist: --check must not touch it.
  Result r = run("--check --config " +
                 writeConfig("check", "driver: serial\nserial: {port: /dev/p3dx-none}\n"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("mission: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok"), std::string::npos) << r.out;
  const std::string walled = testing::TempDir() + "/p3dxd_cli_walled.txt";
  std::ofstream(walled) << "1.5 2\n0.05 0.05\n";  // the second inside the border wall
  r = run("--check --config " + writeConfig("check_bad", "") + " --waypoints " + walled);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("p3dxd: --check: planner: "), std::string::npos) << r.out;
  // Without a mission: a service, which needs a start pose and refuses simulated time.
  const std::string service = testing::TempDir() + "/p3dxd_cli_service.yaml";
  std::ofstream(service) << "map: " << kSource << "/maps/corridor_test.yaml\n"
                         << "telemetry: {enabled: false}\n";
  r = run("--config " + service);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("initial_pose: missing"), std::string::npos) << r.out;
  r = run("--config " + service + " --set initial_pose=[1.5,2,0] --fast");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("a service waits for goals in real time"), std::string::npos) << r.out;
  r = run("--config " + service + " --set initial_pose=[1.5,2,0] --once");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--once: the config has no mission"), std::string::npos) << r.out;
}

TEST(P3dxdCli, AMissingConfigFileIsNamed) {
  const Result r = run("--config /nonexistent/p3dx.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("/nonexistent/p3dx.yaml"), std::string::npos) << r.out;
  EXPECT_NE(run("").status, 0);  // --config is required
}

// An LCM URL that cannot be opened (liblcm refuses the address before any socket) ends the run
// before the robot moves, and the message names the module once.
TEST(P3dxdCli, AnLcmUrlThatCannotBeOpenedIsNamedOnce) {
  const Result r =
      run("--config " + kSource +
          "/config/lab.yaml --fast --set 'telemetry.lcm_url=udpm://300.1.1.1:7667?ttl=0'");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("p3dxd: telemetry: cannot open LCM at 'udpm://300.1.1.1:7667?ttl=0'"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("telemetry: telemetry:"), std::string::npos) << r.out;
}

TEST(P3dxdCli, AFastRunReachesTheGoalAndWritesItsSummary) {
  const std::string summary = testing::TempDir() + "/p3dxd_cli_summary.json";
  std::remove(summary.c_str());
  const Result r =
      run("--config " + writeConfig("ok", "") + " --fast --seed 4 --summary " + summary);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("goal_reached"), std::string::npos) << r.out;
  const std::string json = p3dx::test_support::readText(summary);
  for (const char* key :
       {"\"goal_reached\": true", "\"final_error_m\"", "\"odometry_drift_m\"", "\"estimate_rms_m\"",
        "\"rms_cross_track_m\"", "\"max_cross_track_m\"", "\"collisions\": 0",
        "\"min_clearance_m\"", "\"duration_s\"", "\"cycles\"", "\"lateness_p99_s\"",
        "\"compute_p99_s\"", "\"overruns\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }
}

// A --summary that cannot be written was found only after the whole run (a lab lap: 340 s, a
// real robot driven), which then failed for it; a --record one at the start, with exit 1. Both
// are refused before the robot is touched.
TEST(P3dxdCli, AnOutputThatCannotBeWrittenIsRefusedBeforeTheRun) {
  const std::string file = testing::TempDir() + "/p3dxd_cli_not_a_dir";
  std::ofstream(file) << "a file, not a directory\n";
  for (const std::string option : {"--summary", "--record"}) {
    for (const std::string& path : {file + "/s.json", file + "/sub/s.json", testing::TempDir()}) {
      const Result r = run("--config " + writeConfig("summary_dir", "") + " --fast " + option +
                           " " + path + " --log-level off");
      EXPECT_EQ(r.status, 2) << option << " " << path << ": " << r.out;
      EXPECT_NE(r.out.find("p3dxd: " + option + " " + path + ": "), std::string::npos) << r.out;
      EXPECT_EQ(r.out.find("goal_reached"), std::string::npos) << "it drove first: " << r.out;
    }
  }
}

// True when process @p pid's main thread has SIGTERM in its blocked mask (/proc/PID/status).
bool blocksSigterm(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("SigBlk:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (SIGTERM - 1)) & 1ULL;
    }
  }
  return false;
}

// Starts p3dxd --config @p config --summary @p summary in the background and returns once it
// has SIGTERM blocked: a loaded machine can take seconds to load the libraries and reach main,
// and from then on its signal thread takes SIGTERM.
pid_t startDaemon(const std::string& config, const std::string& summary) {
  std::remove(summary.c_str());
  const pid_t pid = fork();
  if (pid == 0) {
    execl(kBinary.c_str(), kBinary.c_str(), "--config", config.c_str(), "--summary",
          summary.c_str(), "--log-level", "off", static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; pid > 0 && i < 3000 && !blocksSigterm(pid); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pid;
}

// SIGTERM in the middle of a real-time run: the robot is stopped, the summary says so, exit 0.
TEST(P3dxdCli, SigtermStopsTheRunAndExitsZero) {
  const std::string summary = testing::TempDir() + "/p3dxd_cli_sigterm.json";
  const pid_t pid = startDaemon(writeConfig("sigterm", ""), summary);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(blocksSigterm(pid)) << "p3dxd never reached its signal handling";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // let it start driving
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string json = p3dx::test_support::readText(summary);
  EXPECT_NE(json.find("\"outcome\": \"stopped\""), std::string::npos) << json;
}

// An OMPL search may be given up to 600 s: SIGTERM during it ended nothing (the daemon was
// still planning 21 s later). Now the search ends at once: stopped, exit 0, no robot touched.
TEST(P3dxdCli, SigtermDuringALongOmplPlanEndsTheSearch) {
  const std::string summary = testing::TempDir() + "/p3dxd_cli_sigterm_plan.json";
  const pid_t pid = startDaemon(
      writeConfig("sigterm_plan", "planner: {algorithm: rrtstar, ompl_time_limit: 600}\n"),
      summary);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(blocksSigterm(pid)) << "p3dxd never reached its signal handling";
  // The corridor's map loads in milliseconds; RRT* then optimizes until its time limit.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  const bool exited = p3dx::test_support::waitExit(pid, 10.0, status);
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(exited) << "still planning 10 s after SIGTERM";
  std::printf("SIGTERM during an OMPL plan -> exit after %.0f ms\n", took_s * 1e3);
  // What matters is that the search ends at the signal, not at its 600 s limit. The exit
  // itself (freeing RRT*'s tree, writing the summary) took up to 1.15 s on the 2-core
  // machine under a parallel build, so the bound leaves room for a loaded CI machine.
  EXPECT_LT(took_s, 3.0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string json = p3dx::test_support::readText(summary);
  EXPECT_NE(json.find("\"outcome\": \"stopped\""), std::string::npos) << json;
  EXPECT_NE(json.find("stopped while planning"), std::string::npos) << json;
}

}  // namespace
