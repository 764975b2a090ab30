// p3dx-emu as a subprocess: an option outside what it can mean is a one-line usage error (exit 2)
// naming the option, not an emulator that quietly does something else.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/subprocess.hpp"

namespace {

const std::string kBinary = std::string(P3DX_BINARY_DIR) + "/apps/p3dx-emu/p3dx-emu";

TEST(P3dxEmuCli, OptionsOutOfRangeAreUsageErrors) {
  // Before: --tcp 99999 listened on port 34463 (99999 mod 65536), --tcp -5 opened a pty,
  // --corrupt 5 and --watchdog -1 were taken, --duration -1 ran until killed, and
  // --pose 1,2,3junk started at (1, 2, 3).
  const std::vector<std::string> cases = {
      "--tcp 99999",    "--tcp -5",           "--corrupt 5",      "--drop -0.1",
      "--garbage 1.5",  "--input-corrupt 2",  "--watchdog -1",    "--watchdog 0",
      "--accel 0",      "--rot-accel -2",     "--duration -1",    "--status-period -1",
      "--stall-for -1", "--drop-link-for -1", "--pose 1,2,3junk", "--pose 1,nan,0",
  };
  for (const std::string& c : cases) {
    const p3dx::test_support::CommandResult r =
        p3dx::test_support::runMerged("timeout 10 " + kBinary + " " + c + " --duration 0.2");
    EXPECT_EQ(r.status, 2) << c << ": " << r.out;
    EXPECT_EQ(r.out.rfind("p3dx-emu: ", 0), 0u) << c << ": " << r.out;
    EXPECT_NE(r.out.find(c.substr(0, c.find(' '))), std::string::npos) << c << ": " << r.out;
  }
}

TEST(P3dxEmuCli, ValidOptionsRun) {
  const p3dx::test_support::CommandResult r = p3dx::test_support::runMerged(
      "timeout 10 " + kBinary +
      " --tcp 0 --corrupt 0.5 --watchdog 2 --pose 1,2,0.5 --duration 0.2 --status-period 0");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.rfind("127.0.0.1:", 0), 0u) << r.out;
}

}  // namespace
