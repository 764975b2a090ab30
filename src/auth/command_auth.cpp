#include "p3dx/auth/command_auth.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "p3dx/io/files.hpp"

namespace p3dx::auth {

namespace {

constexpr const char* kSecretTag = "p3dx-ed25519-secret";
constexpr const char* kPublicTag = "p3dx-ed25519-public";
// A key file is one short line; anything longer is not one.
constexpr std::size_t kMaxKeyFileBytes = 4096;

void startSodium() {
  // Idempotent and thread-safe (libsodium's documentation); -1 only when it cannot start.
  if (sodium_init() < 0) throw AuthError("libsodium cannot be initialized");
}

std::string base64(const std::uint8_t* bytes, std::size_t n) {
  std::string out(sodium_base64_ENCODED_LEN(n, sodium_base64_VARIANT_ORIGINAL), '\0');
  sodium_bin2base64(out.data(), out.size(), bytes, n, sodium_base64_VARIANT_ORIGINAL);
  out.resize(std::strlen(out.c_str()));
  return out;
}

// The key of a file "TAG BASE64\n" of exactly @p n bytes.
template <std::size_t N>
std::array<std::uint8_t, N> readKeyFile(const std::string& path, const char* tag) {
  std::string text;
  try {
    text = io::readFile(path, kMaxKeyFileBytes);
  } catch (const io::FileError& e) {
    throw AuthError(e.what());
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) {
    text.pop_back();
  }
  const std::string prefix = std::string(tag) + " ";
  if (text.compare(0, prefix.size(), prefix) != 0) {
    throw AuthError(path + ": not a p3dx key file (expected a line '" + tag + " BASE64')");
  }
  const std::string b64 = text.substr(prefix.size());
  std::array<std::uint8_t, N> key{};
  std::size_t len = 0;
  if (sodium_base642bin(key.data(), key.size(), b64.c_str(), b64.size(), nullptr, &len, nullptr,
                        sodium_base64_VARIANT_ORIGINAL) != 0 ||
      len != N) {
    throw AuthError(path + ": the key is not " + std::to_string(N) + " bytes of base64");
  }
  return key;
}

void writeNewFile(const std::string& path, const std::string& text, mode_t mode) {
  // O_EXCL: a key is never overwritten (losing the old one would lock its owner out).
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) throw AuthError(path + ": " + std::strerror(errno));
  io::Fd owned(fd);
  if (::fchmod(fd, mode) != 0) throw AuthError(path + ": " + std::strerror(errno));
  const int err = io::writeAll(fd, text.data(), text.size());
  if (err != 0 || ::fsync(fd) != 0) {
    const int e = err != 0 ? err : errno;
    ::unlink(path.c_str());
    throw AuthError(path + ": " + std::strerror(e));
  }
}

}  // namespace

KeyPair generateKeyPair() {
  startSodium();
  KeyPair k;
  crypto_sign_ed25519_keypair(k.public_key.data(), k.secret_key.data());
  return k;
}

PublicKey publicKeyOf(const SecretKey& secret_key) {
  startSodium();
  PublicKey pk{};
  crypto_sign_ed25519_sk_to_pk(pk.data(), secret_key.data());
  return pk;
}

KeyId keyIdOf(const PublicKey& public_key) {
  startSodium();
  KeyId id{};
  crypto_generichash(id.data(), id.size(), public_key.data(), public_key.size(), nullptr, 0);
  return id;
}

std::string keyIdHex(const KeyId& id) {
  char hex[kKeyIdBytes * 2 + 1];
  sodium_bin2hex(hex, sizeof hex, id.data(), id.size());
  return hex;
}

void writeKeyFiles(const std::string& path, const KeyPair& keys) {
  startSodium();
  const std::string pub_path = path + ".pub";
  struct stat st {};
  if (::lstat(pub_path.c_str(), &st) == 0) throw AuthError(pub_path + ": exists already");
  writeNewFile(
      path, std::string(kSecretTag) + " " + base64(keys.secret_key.data(), kSecretKeyBytes) + "\n",
      0600);
  writeNewFile(
      pub_path,
      std::string(kPublicTag) + " " + base64(keys.public_key.data(), kPublicKeyBytes) + "\n", 0644);
}

SecretKey readSecretKey(const std::string& path) {
  startSodium();
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && (st.st_mode & 077) != 0) {
    throw AuthError(path + ": a secret key readable by others is refused (chmod 600 it)");
  }
  const SecretKey sk = readKeyFile<kSecretKeyBytes>(path, kSecretTag);
  // libsodium's secret key carries its public half: a file whose halves disagree is corrupt.
  PublicKey derived{};
  crypto_sign_ed25519_sk_to_pk(derived.data(), sk.data());
  PublicKey seed_pk{};
  SecretKey rebuilt{};
  crypto_sign_ed25519_seed_keypair(seed_pk.data(), rebuilt.data(), sk.data());
  if (seed_pk != derived) throw AuthError(path + ": the secret key is corrupt");
  return sk;
}

PublicKey readPublicKey(const std::string& path) {
  startSodium();
  return readKeyFile<kPublicKeyBytes>(path, kPublicTag);
}

std::vector<std::uint8_t> signedBytes(const p3dx::command_t& cmd) {
  p3dx::command_t copy = cmd;
  copy.sig_len = 0;
  copy.signature.clear();
  const int size = copy.getEncodedSize();
  if (size < 0) return {};
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
  if (copy.encode(out.data(), 0, size) != size) return {};
  return out;
}

void sign(p3dx::command_t& cmd, const SecretKey& secret_key) {
  startSodium();
  const KeyId id = keyIdOf(publicKeyOf(secret_key));
  for (std::size_t i = 0; i < kKeyIdBytes; ++i) cmd.key_id[i] = static_cast<std::int8_t>(id[i]);
  const std::vector<std::uint8_t> bytes = signedBytes(cmd);
  if (bytes.empty()) throw AuthError("the command cannot be encoded");
  std::array<std::uint8_t, kSignatureBytes> sig{};
  crypto_sign_ed25519_detached(sig.data(), nullptr, bytes.data(), bytes.size(), secret_key.data());
  cmd.sig_len = static_cast<std::int16_t>(kSignatureBytes);
  cmd.signature.assign(sig.begin(), sig.end());
}

bool signatureValid(const p3dx::command_t& cmd, const PublicKey& public_key) {
  if (cmd.sig_len != static_cast<std::int16_t>(kSignatureBytes) ||
      cmd.signature.size() != kSignatureBytes) {
    return false;
  }
  startSodium();
  const std::vector<std::uint8_t> bytes = signedBytes(cmd);
  if (bytes.empty()) return false;
  std::array<std::uint8_t, kSignatureBytes> sig{};
  for (std::size_t i = 0; i < kSignatureBytes; ++i) {
    sig[i] = static_cast<std::uint8_t>(cmd.signature[i]);
  }
  return crypto_sign_ed25519_verify_detached(sig.data(), bytes.data(), bytes.size(),
                                             public_key.data()) == 0;
}

const char* verdictName(Verdict verdict) noexcept {
  switch (verdict) {
    case Verdict::kAccepted:
      return "accepted";
    case Verdict::kUnsigned:
      return "unsigned";
    case Verdict::kUnknownKey:
      return "unknown key";
    case Verdict::kBadSignature:
      return "bad signature";
    case Verdict::kReplayed:
      return "replayed (sequence number not above the last accepted)";
    case Verdict::kStale:
      return "stale (its time is too far from the daemon's clock)";
  }
  return "unknown";
}

CommandVerifier::CommandVerifier(const std::vector<PublicKey>& keys, VerifierOptions options)
    : options_(options) {
  if (!(options_.max_clock_skew_s >= 0.0) || !std::isfinite(options_.max_clock_skew_s)) {
    throw std::invalid_argument("command verifier: max_clock_skew_s must be finite and >= 0");
  }
  for (const PublicKey& k : keys) keys_[keyIdOf(k)].key = k;
}

Verdict CommandVerifier::check(const p3dx::command_t& cmd, std::int64_t now_us) {
  if (cmd.sig_len == 0) return Verdict::kUnsigned;
  KeyId id{};
  for (std::size_t i = 0; i < kKeyIdBytes; ++i) id[i] = static_cast<std::uint8_t>(cmd.key_id[i]);
  const auto it = keys_.find(id);
  if (it == keys_.end()) return Verdict::kUnknownKey;
  Known& known = it->second;
  if (!signatureValid(cmd, known.key)) return Verdict::kBadSignature;
  const double skew_s =
      std::abs(static_cast<double>(cmd.utime) - static_cast<double>(now_us)) * 1e-6;
  if (!(skew_s <= options_.max_clock_skew_s)) return Verdict::kStale;
  if (known.seen && cmd.seq <= known.last_seq) return Verdict::kReplayed;
  known.seen = true;
  known.last_seq = cmd.seq;
  return Verdict::kAccepted;
}

}  // namespace p3dx::auth
