#pragma once
/// @file
/// Runs a command line in a shell for the tool tests and captures its exit status and output.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace p3dx::telemetry::test {

/// Exit status and output of a command.
struct ToolResult {
  int status = -1;  ///< exit status; 128 + N when killed by signal N
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A path under the test temp dir, unique to this process.
inline std::string tempPath(const std::string& name) {
  return testing::TempDir() + "/p3dx_tools_" + std::to_string(::getpid()) + "_" + name;
}

/// Runs @p command with /bin/sh; stdout and stderr are captured.
inline ToolResult runTool(const std::string& command) {
  static int counter = 0;
  const std::string base = tempPath("run" + std::to_string(counter++));
  const std::string cmd = "{ " + command + "; } >" + base + ".out 2>" + base + ".err";
  const int raw = std::system(cmd.c_str());
  ToolResult r;
  if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  if (raw != -1 && WIFSIGNALED(raw)) r.status = 128 + WTERMSIG(raw);
  r.out = readText(base + ".out");
  r.err = readText(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

inline const std::string kP3spy = P3DX_BINARY_DIR "/apps/p3spy/p3spy";
inline const std::string kP3report = P3DX_BINARY_DIR "/apps/p3report/p3report";
inline const std::string kFakeRun = P3DX_BINARY_DIR "/test/telemetry/p3dx_fake_run";

}  // namespace p3dx::telemetry::test
