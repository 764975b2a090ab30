#pragma once
/// @file
/// Runs a command line with /bin/sh for the tests of the programs, capturing its exit status and
/// output, and the small file helpers those tests need.

#include <sys/types.h>

#include <string>

namespace p3dx::test_support {

/// Exit status and output of a command.
struct CommandResult {
  int status = -1;  ///< exit status; 128 + N when killed by signal N
  std::string out;  ///< stdout (with stderr too, from runMerged)
  std::string err;  ///< stderr (empty from runMerged)
};

/// Runs @p command with /bin/sh; stdout and stderr are captured apart.
CommandResult run(const std::string& command);

/// Runs @p command with /bin/sh; stdout and stderr are captured together in `out`, in the order
/// written (2>&1).
CommandResult runMerged(const std::string& command);

/// Waits up to @p timeout_s for child @p pid to exit; true with its waitpid status when it did.
/// Otherwise false, and the child is killed (SIGKILL) and reaped: a hung child never outlives
/// its test.
bool waitExit(pid_t pid, double timeout_s, int& status);

/// The whole content of a file; empty when it cannot be read.
std::string readText(const std::string& path);

/// A path under the test temporary directory, unique to this process.
std::string tempPath(const std::string& name);

}  // namespace p3dx::test_support
