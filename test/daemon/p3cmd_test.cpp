// p3cmd as a subprocess on memq:// (it publishes to nobody, which LCM accepts): with --no-wait
// the message it prints is the command asked for; waiting, no answer is a failure; usage errors
// exit 2 and bad URLs 1. (Its conversations with a daemon: service_test.cpp.)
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
  const Result r = runTool("stop --no-wait --reason operator --url memq://");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(R"("type":"p3dx.command_t")"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(R"("command":2,"reason":"operator")"), std::string::npos) << r.out;
}

TEST(P3cmd, SendsAPlanRequest) {
  const Result r = runTool("plan --no-wait --url memq://");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(R"("command":1,)"), std::string::npos) << r.out;
}

TEST(P3cmd, RefusesAnUnknownCommandAndABadUrl) {
  EXPECT_EQ(runTool("go --url memq://").status, 2);
  EXPECT_EQ(runTool("").status, 2);
  EXPECT_EQ(runTool("goto 1 --url memq://").status, 2);
  // Coordinates that parse as doubles but are no place.
  const Result nan = runTool("goto 1 nan --no-wait --url memq://");
  EXPECT_EQ(nan.status, 2) << nan.out;
  EXPECT_NE(nan.out.find("'nan' is not a finite number"), std::string::npos) << nan.out;
  EXPECT_EQ(runTool("goto 1 2 inf --no-wait --url memq://").status, 2);
  EXPECT_EQ(runTool("pose 1 2 -inf --no-wait --url memq://").status, 2);
  EXPECT_EQ(runTool("goto 1 2 0.5 --no-wait --url memq://").status, 0);
  EXPECT_EQ(runTool("--robot Bad plan --url memq://").status, 2);
  const Result none = runTool("--timeout 0.2 stop --url memq://");
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.out.find("no answer from robot 'p3dx'"), std::string::npos) << none.out;
  const Result r = runTool("plan --url bogus://x");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("cannot open LCM URL 'bogus://x'"), std::string::npos) << r.out;
}

}  // namespace
