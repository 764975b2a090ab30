// Signed commands: a signature covers every field, the verifier refuses unknown keys, bad
// signatures, replays and stale times, and key files are refused when they are unsafe.
#include "p3dx/auth/command_auth.hpp"

#include <sys/stat.h>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "p3dx/telemetry/messages.hpp"
#include "support/temp_dir.hpp"

namespace p3dx::auth {
namespace {

constexpr std::int64_t kNow = 1'800'000'000'000'000;  // us since the epoch, 2027

p3dx::command_t gotoCommand(std::int64_t seq, std::int64_t utime = kNow) {
  p3dx::command_t c{};
  c.utime = utime;
  c.robot = "p3dx";
  c.command = p3dx::command_t::CMD_GOTO;
  c.reason = "test";
  c.seq = seq;
  c.n = 1;
  c.x = {20.0};
  c.y = {5.5};
  c.theta = {std::numeric_limits<double>::quiet_NaN()};
  c.sig_len = 0;
  return c;
}

// Encodes and decodes, as the network does.
p3dx::command_t overTheWire(const p3dx::command_t& c) {
  const std::vector<std::uint8_t> bytes = telemetry::encode(c);
  p3dx::command_t out{};
  EXPECT_TRUE(telemetry::decode(bytes, out));
  return out;
}

TEST(CommandAuth, SignedCommandVerifiesAfterTheWire) {
  const KeyPair k = generateKeyPair();
  p3dx::command_t c = gotoCommand(1);
  sign(c, k.secret_key);
  EXPECT_EQ(c.sig_len, 64);
  EXPECT_TRUE(signatureValid(overTheWire(c), k.public_key));
  EXPECT_FALSE(signatureValid(overTheWire(c), generateKeyPair().public_key));
}

TEST(CommandAuth, EveryFieldIsCovered) {
  const KeyPair k = generateKeyPair();
  p3dx::command_t c = gotoCommand(7);
  sign(c, k.secret_key);
  auto tampered = [&](auto change) {
    p3dx::command_t t = c;
    change(t);
    return !signatureValid(t, k.public_key);
  };
  EXPECT_TRUE(tampered([](p3dx::command_t& t) { t.x[0] += 0.01; }));
  EXPECT_TRUE(tampered([](p3dx::command_t& t) { t.robot = "alpha"; }));
  EXPECT_TRUE(tampered([](p3dx::command_t& t) { t.command = p3dx::command_t::CMD_SET_POSE; }));
  EXPECT_TRUE(tampered([](p3dx::command_t& t) { t.seq = 8; }));
  EXPECT_TRUE(tampered([](p3dx::command_t& t) { t.utime += 1; }));
  EXPECT_TRUE(tampered([](p3dx::command_t& t) { t.reason = "other"; }));
  EXPECT_TRUE(tampered([](p3dx::command_t& t) { t.key_id[0] ^= 1; }));
  EXPECT_TRUE(tampered([](p3dx::command_t& t) { t.signature[10] ^= 4; }));
  EXPECT_TRUE(tampered([](p3dx::command_t& t) {
    t.sig_len = 0;
    t.signature.clear();
  }));
}

TEST(CommandVerifier, AcceptsOnlyListedKeysNewSequencesAndTimelyCommands) {
  const KeyPair operator_key = generateKeyPair();
  const KeyPair stranger = generateKeyPair();
  CommandVerifier v({operator_key.public_key});
  EXPECT_EQ(v.keyCount(), 1u);

  EXPECT_EQ(v.check(gotoCommand(1), kNow), Verdict::kUnsigned);

  p3dx::command_t foreign = gotoCommand(1);
  sign(foreign, stranger.secret_key);
  EXPECT_EQ(v.check(foreign, kNow), Verdict::kUnknownKey);

  p3dx::command_t forged = gotoCommand(1);
  sign(forged, operator_key.secret_key);
  forged.x[0] = 0.0;  // changed after signing
  EXPECT_EQ(v.check(forged, kNow), Verdict::kBadSignature);

  p3dx::command_t first = gotoCommand(10);
  sign(first, operator_key.secret_key);
  EXPECT_EQ(v.check(first, kNow), Verdict::kAccepted);
  EXPECT_EQ(v.check(first, kNow + 1000), Verdict::kReplayed);  // the captured packet again

  p3dx::command_t older = gotoCommand(9);
  sign(older, operator_key.secret_key);
  EXPECT_EQ(v.check(older, kNow), Verdict::kReplayed);

  p3dx::command_t late = gotoCommand(11, kNow - 31'000'000);
  sign(late, operator_key.secret_key);
  EXPECT_EQ(v.check(late, kNow), Verdict::kStale);
  p3dx::command_t early = gotoCommand(12, kNow + 31'000'000);
  sign(early, operator_key.secret_key);
  EXPECT_EQ(v.check(early, kNow), Verdict::kStale);

  p3dx::command_t next = gotoCommand(13, kNow - 29'000'000);
  sign(next, operator_key.secret_key);
  EXPECT_EQ(v.check(next, kNow), Verdict::kAccepted);
}

TEST(CommandVerifier, RejectsABadSkew) {
  VerifierOptions o;
  o.max_clock_skew_s = std::nan("");
  EXPECT_THROW(CommandVerifier({}, o), std::invalid_argument);
}

class KeyFiles : public test::TempDirTest {
 protected:
  KeyFiles() : TempDirTest("p3dx_key_files_") {}
};

TEST_F(KeyFiles, RoundTripWithSafeModes) {
  const std::string path = (dir_ / "operator").string();
  const KeyPair k = generateKeyPair();
  writeKeyFiles(path, k);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(::stat((path + ".pub").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  EXPECT_EQ(readSecretKey(path), k.secret_key);
  EXPECT_EQ(readPublicKey(path + ".pub"), k.public_key);
  EXPECT_EQ(publicKeyOf(k.secret_key), k.public_key);
  EXPECT_EQ(keyIdHex(keyIdOf(k.public_key)).size(), 16u);
  // Never overwritten: a second keygen to the same name fails and the first key stays.
  EXPECT_THROW(writeKeyFiles(path, generateKeyPair()), AuthError);
  EXPECT_EQ(readSecretKey(path), k.secret_key);
}

TEST_F(KeyFiles, RefusesUnsafeOrCorruptFiles) {
  const std::string path = (dir_ / "operator").string();
  writeKeyFiles(path, generateKeyPair());
  ASSERT_EQ(::chmod(path.c_str(), 0644), 0);
  EXPECT_THROW(readSecretKey(path), AuthError);  // readable by others
  EXPECT_THROW(readPublicKey(write("garbage.pub", "ssh-ed25519 AAAA\n")), AuthError);
  EXPECT_THROW(readPublicKey(write("short.pub", "p3dx-ed25519-public AAAA\n")), AuthError);
  EXPECT_THROW(readPublicKey((dir_ / "missing.pub").string()), AuthError);
  EXPECT_THROW(readPublicKey("/dev/zero"), AuthError);
}

}  // namespace
}  // namespace p3dx::auth
