// p3cmd as a subprocess on memq:// (it publishes to nobody, which LCM accepts): the message it
// prints is the command asked for; usage errors and bad URLs exit 1.
#include <string>

#include <gtest/gtest.h>

#include "support/subprocess.hpp"

namespace {

using Result = p3dx::test_support::CommandResult;

const std::string kBinary = std::string(P3DX_BINARY_DIR) + "/apps/p3cmd/p3cmd";

// stdout and stderr together in `out`.
Result runTool(const std::string& args) {
  return p3dx::test_support::runMerged(kBinary + " " + args);
}

TEST(P3cmd, SendsAStopWithItsReason) {
  const Result r = runTool("stop --reason operator --url memq://");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(R"("type":"p3dx.command_t")"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(R"("command":2,"reason":"operator")"), std::string::npos) << r.out;
}

TEST(P3cmd, SendsAPlanRequest) {
  const Result r = runTool("plan --url memq://");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(R"("command":1,)"), std::string::npos) << r.out;
}

TEST(P3cmd, RefusesAnUnknownCommandAndABadUrl) {
  EXPECT_EQ(runTool("go --url memq://").status, 1);
  EXPECT_EQ(runTool("").status, 1);
  const Result r = runTool("plan --url bogus://x");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("cannot open LCM URL 'bogus://x'"), std::string::npos) << r.out;
}

}  // namespace
