#pragma once
/// @file
/// Who may command the robot (docs/service.md, "Only those allowed"): Ed25519 signatures
/// (libsodium) over a p3dx::command_t, the key files of p3cmd, and the daemon's check of a
/// command against the public keys it accepts, the sender's sequence numbers and its clock.
///
/// What is signed: the command encoded by LCM with `sig_len` 0 and `signature` empty, so that
/// every field (robot name, command, points, sequence number, time, key id) is covered and the
/// bytes are the same on both ends (LCM's encoding is canonical).

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "p3dx/command_t.hpp"

namespace p3dx::auth {

inline constexpr std::size_t kPublicKeyBytes = 32;
inline constexpr std::size_t kSecretKeyBytes = 64;
inline constexpr std::size_t kSignatureBytes = 64;
inline constexpr std::size_t kKeyIdBytes = 8;

using PublicKey = std::array<std::uint8_t, kPublicKeyBytes>;
using SecretKey = std::array<std::uint8_t, kSecretKeyBytes>;  ///< libsodium's seed + public key
using KeyId = std::array<std::uint8_t, kKeyIdBytes>;

/// A key cannot be made, read or written; what() names the file and the problem.
class AuthError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct KeyPair {
  PublicKey public_key{};
  SecretKey secret_key{};
};

/// A fresh key pair from the system's randomness. @throws AuthError when libsodium cannot start.
KeyPair generateKeyPair();

/// The public key of a secret key.
PublicKey publicKeyOf(const SecretKey& secret_key);

/// The key id: the first 8 bytes of BLAKE2b(public key), as carried in command_t::key_id.
KeyId keyIdOf(const PublicKey& public_key);

/// The key id in hex (16 characters), for messages and logs.
std::string keyIdHex(const KeyId& id);

/// Writes @p keys: the secret key to @p path (created with mode 0600; an existing file is
/// never overwritten) and the public key to `path.pub` (mode 0644). One text line each,
/// "p3dx-ed25519-secret BASE64" / "p3dx-ed25519-public BASE64". @throws AuthError.
void writeKeyFiles(const std::string& path, const KeyPair& keys);

/// Reads a secret key file. Refuses one that others may read (mode & 077), as ssh does.
/// @throws AuthError naming the file.
SecretKey readSecretKey(const std::string& path);

/// Reads a public key file. @throws AuthError naming the file.
PublicKey readPublicKey(const std::string& path);

/// The bytes a signature covers: @p cmd encoded with sig_len 0. Empty when it cannot be encoded.
std::vector<std::uint8_t> signedBytes(const p3dx::command_t& cmd);

/// Signs @p cmd in place: key_id, sig_len = 64 and the signature. Sign after setting every
/// other field. @throws AuthError when the command cannot be encoded.
void sign(p3dx::command_t& cmd, const SecretKey& secret_key);

/// True when @p cmd carries a valid signature by @p public_key.
bool signatureValid(const p3dx::command_t& cmd, const PublicKey& public_key);

/// The daemon's verdict on a command.
enum class Verdict {
  kAccepted,      ///< signed by a listed key, newer than the sender's last, on time
  kUnsigned,      ///< no signature
  kUnknownKey,    ///< signed by a key the daemon does not list
  kBadSignature,  ///< the signature does not match the bytes
  kReplayed,      ///< a sequence number not above the last one accepted from that key
  kStale,         ///< its time is too far from the daemon's clock
};

/// A short phrase saying why, e.g. "bad signature", for replies and the status.
const char* verdictName(Verdict verdict) noexcept;

/// What the daemon accepts.
struct VerifierOptions {
  /// A command whose utime is further than this from the daemon's wall clock is stale, s. It
  /// bounds how long a captured packet can be replayed against a daemon that has restarted
  /// (and so forgot the sequence numbers it saw).
  double max_clock_skew_s = 30.0;
};

/// Checks commands against a set of public keys. Not thread-safe: one listener thread owns it.
class CommandVerifier {
 public:
  /// @throws std::invalid_argument for a negative or non-finite clock skew.
  CommandVerifier(const std::vector<PublicKey>& keys, VerifierOptions options = {});

  /// The verdict on @p cmd received at @p now_us (us since the Unix epoch). An accepted
  /// command's sequence number becomes its key's last; nothing else changes any state.
  Verdict check(const p3dx::command_t& cmd, std::int64_t now_us);

  std::size_t keyCount() const { return keys_.size(); }

 private:
  struct Known {
    PublicKey key{};
    bool seen = false;
    std::int64_t last_seq = 0;
  };
  std::map<KeyId, Known> keys_;
  VerifierOptions options_;
};

}  // namespace p3dx::auth
