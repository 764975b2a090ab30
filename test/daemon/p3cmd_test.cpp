// p3cmd as a subprocess on memq:// (it publishes to nobody, which LCM accepts): the message it
// prints is the command asked for; usage errors and bad URLs exit 1.
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace {

const std::string kBinary = std::string(P3DX_BINARY_DIR) + "/apps/p3cmd/p3cmd";

struct Result {
  int status = -1;
  std::string output;
};

Result runTool(const std::string& args) {
  Result r;
  FILE* p = popen((kBinary + " " + args + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

TEST(P3cmd, SendsAStopWithItsReason) {
  const Result r = runTool("stop --reason operator --url memq://");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(R"("type":"p3dx.command_t")"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(R"("command":2,"reason":"operator")"), std::string::npos) << r.output;
}

TEST(P3cmd, SendsAPlanRequest) {
  const Result r = runTool("plan --url memq://");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(R"("command":1,)"), std::string::npos) << r.output;
}

TEST(P3cmd, RefusesAnUnknownCommandAndABadUrl) {
  EXPECT_EQ(runTool("go --url memq://").status, 1);
  EXPECT_EQ(runTool("").status, 1);
  const Result r = runTool("plan --url bogus://x");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cannot open LCM URL 'bogus://x'"), std::string::npos) << r.output;
}

}  // namespace
