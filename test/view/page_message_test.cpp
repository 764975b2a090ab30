// What a page may send: commands built as p3cmd builds them (and accepted by the daemon's
// verifier once signed), replay controls, and clear refusals of anything else.

#include "p3dx/view/page_message.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "p3dx/auth/command_auth.hpp"

namespace p3dx::view {
namespace {

constexpr std::int64_t kNow = 1700000000000000;

TEST(PageMessage, GotoWithAndWithoutHeading) {
  PageMessage m = parsePageMessage(
      R"({"type":"command","command":"goto","x":1.5,"y":-2,"theta":0.5})", {"alpha"}, kNow);
  ASSERT_EQ(m.kind, PageMessage::Kind::kCommand);
  const p3dx::command_t& c = m.command;
  EXPECT_EQ(c.command, p3dx::command_t::CMD_GOTO);
  EXPECT_EQ(c.robot, "alpha");
  EXPECT_EQ(c.utime, kNow);
  EXPECT_EQ(c.seq, kNow);
  ASSERT_EQ(c.n, 1);
  EXPECT_EQ(c.x[0], 1.5);
  EXPECT_EQ(c.y[0], -2.0);
  EXPECT_EQ(c.theta[0], 0.5);
  EXPECT_EQ(c.sig_len, 0);
  m = parsePageMessage(R"({"type":"command","command":"goto","x":1,"y":2,"theta":null})", {"a"},
                       kNow);
  EXPECT_TRUE(std::isnan(m.command.theta[0]));  // any heading, as p3cmd goto X Y
}

// Several robots on one page: a command goes to the robot the page names, one of those shown.
TEST(PageMessage, CommandsAddressedToTheRobotNamedAmongThoseShown) {
  const std::vector<std::string> robots = {"alpha", "bravo"};
  EXPECT_EQ(parsePageMessage(R"({"type":"command","command":"stop"})", robots, kNow).command.robot,
            "alpha");  // none named: the first
  EXPECT_EQ(parsePageMessage(R"({"type":"command","command":"goto","x":1,"y":2,"robot":"bravo"})",
                             robots, kNow)
                .command.robot,
            "bravo");
  for (const char* bad : {R"({"type":"command","command":"stop","robot":"charlie"})",
                          R"({"type":"command","command":"stop","robot":"ALPHA"})",
                          R"({"type":"command","command":"stop","robot":7})"}) {
    EXPECT_THROW(parsePageMessage(bad, robots, kNow), PageMessageError) << bad;
  }
  EXPECT_THROW(parsePageMessage(R"({"type":"command","command":"stop"})", {}, kNow),
               PageMessageError);
}

TEST(PageMessage, MissionControls) {
  const std::pair<const char*, int> cases[] = {{"pause", p3dx::command_t::CMD_PAUSE},
                                               {"resume", p3dx::command_t::CMD_RESUME},
                                               {"cancel", p3dx::command_t::CMD_CANCEL},
                                               {"stop", p3dx::command_t::CMD_STOP}};
  for (const auto& [name, code] : cases) {
    const PageMessage m = parsePageMessage(
        std::string(R"({"type":"command","command":")") + name + "\"}", {"p3dx"}, kNow);
    EXPECT_EQ(m.command.command, code) << name;
    EXPECT_EQ(m.command.n, 0);
  }
}

TEST(PageMessage, SignedCommandIsAcceptedByTheDaemonsVerifier) {
  const auth::KeyPair k = auth::generateKeyPair();
  PageMessage m =
      parsePageMessage(R"({"type":"command","command":"goto","x":3,"y":4})", {"p3dx"}, kNow);
  auth::sign(m.command, k.secret_key);
  auth::CommandVerifier v({k.public_key});
  EXPECT_EQ(v.check(m.command, kNow + 1000), auth::Verdict::kAccepted);
  m.command.x[0] = 30.0;  // altered after signing
  EXPECT_EQ(auth::CommandVerifier({k.public_key}).check(m.command, kNow),
            auth::Verdict::kBadSignature);
}

TEST(PageMessage, ReplayControls) {
  const PageMessage m =
      parsePageMessage(R"({"type":"replay","play":false,"speed":5,"seek":12.5})", {"p3dx"}, kNow);
  ASSERT_EQ(m.kind, PageMessage::Kind::kReplay);
  EXPECT_EQ(m.replay.play, false);
  EXPECT_EQ(m.replay.speed, 5.0);
  EXPECT_EQ(m.replay.seek_s, 12.5);
  EXPECT_FALSE(parsePageMessage(R"({"type":"replay"})", {"p3dx"}, kNow).replay.play);
}

TEST(PageMessage, RefusesWhatIsNotAValidMessage) {
  for (const char* bad : {"", "not json", "[1,2]", "{}", R"({"type":3})", R"({"type":"other"})",
                          R"({"type":"command"})", R"({"type":"command","command":"fly"})",
                          R"({"type":"command","command":"goto","x":1})",
                          R"({"type":"command","command":"goto","x":"1","y":2})",
                          R"({"type":"command","command":"goto","x":1,"y":2,"theta":"n"})",
                          R"({"type":"replay","speed":0})", R"({"type":"replay","speed":1000})",
                          R"({"type":"replay","seek":-1})", R"({"type":"replay","play":1})"}) {
    EXPECT_THROW(parsePageMessage(bad, {"p3dx"}, kNow), PageMessageError) << bad;
  }
  EXPECT_EQ(errorFrame("no \"key\""), R"({"error":"no \"key\"","type":"error"})");
}

}  // namespace
}  // namespace p3dx::view
