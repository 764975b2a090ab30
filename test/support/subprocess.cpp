#include "support/subprocess.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

namespace p3dx::test_support {
namespace {

int exitStatus(int raw) {
  if (raw != -1 && WIFEXITED(raw)) return WEXITSTATUS(raw);
  if (raw != -1 && WIFSIGNALED(raw)) return 128 + WTERMSIG(raw);
  return -1;
}

// Files for the output of one run: unique within the process, which tempPath makes unique.
std::string runBase() {
  static std::atomic<int> counter{0};
  return tempPath("run" + std::to_string(counter++));
}

}  // namespace

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/p3dx_test_" + std::to_string(::getpid()) + "_" + name;
}

CommandResult run(const std::string& command) {
  const std::string base = runBase();
  const std::string cmd = "{ " + command + "; } >" + base + ".out 2>" + base + ".err";
  CommandResult r;
  r.status = exitStatus(std::system(cmd.c_str()));
  r.out = readText(base + ".out");
  r.err = readText(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

CommandResult runMerged(const std::string& command) {
  const std::string base = runBase();
  const std::string cmd = "{ " + command + "; } >" + base + ".out 2>&1";
  CommandResult r;
  r.status = exitStatus(std::system(cmd.c_str()));
  r.out = readText(base + ".out");
  std::remove((base + ".out").c_str());
  return r;
}

bool waitExit(pid_t pid, double timeout_s, int& status) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    if (waitpid(pid, &status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return false;
}

}  // namespace p3dx::test_support
