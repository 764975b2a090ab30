#pragma once
/// @file
/// ARCOS packet codec (docs/arcos.md, "Packet format", "Checksum", "Arguments"): framing
/// `FA FB count type data checksum`, the checksum (high byte first), argument encoding (0x3B /
/// 0x1B sign-magnitude / 0x2B string) and a streaming receiver that resynchronises on `FA FB`.
///
/// Everything here is pure or owns only its own buffer; nothing blocks, nothing throws except
/// the encoders on out-of-range input (documented per function).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace p3dx::arcos {

inline constexpr std::uint8_t kHeader0 = 0xFA;    ///< first header byte
inline constexpr std::uint8_t kHeader1 = 0xFB;    ///< second header byte
inline constexpr std::uint8_t kArgInt = 0x3B;     ///< positive (or zero) integer argument
inline constexpr std::uint8_t kArgNegInt = 0x1B;  ///< negative integer, magnitude follows
inline constexpr std::uint8_t kArgString = 0x2B;  ///< length-prefixed string argument
inline constexpr std::size_t kMaxCount = 255;     ///< largest byte count (unsigned)
inline constexpr std::size_t kMinCount = 3;       ///< type byte + 2 checksum bytes
/// Largest payload (type + data) of a packet: count - 2.
inline constexpr std::size_t kMaxPayload = kMaxCount - 2;
/// Longest string argument we send (ARIA comStr refuses > 199; keeps packets <= 200 bytes).
inline constexpr std::size_t kMaxStringArg = 190;

/// The ARCOS checksum over `n` bytes starting at the type byte: bytes taken in pairs as
/// (first << 8 | second) added modulo 2^16; an odd last byte is XORed into the low byte.
std::uint16_t checksum(const std::uint8_t* bytes, std::size_t n);

/// A received or to-be-sent packet: the type (robot->client) or command number
/// (client->robot) and the data bytes between the type byte and the checksum.
struct Packet {
  std::uint8_t type = 0;
  std::vector<std::uint8_t> data;
};

/// Frames a payload: header, count = 1 + data.size() + 2, type, data, checksum.
/// @throws std::length_error when data.size() > kMaxPayload - 1.
std::vector<std::uint8_t> encodePacket(std::uint8_t type, const std::uint8_t* data, std::size_t n);
/// Convenience overload of encodePacket for a Packet.
std::vector<std::uint8_t> encodePacket(const Packet& packet);

/// A command without argument (e.g. SYNC0 -> FA FB 03 00 00 00).
std::vector<std::uint8_t> encodeCommand(std::uint8_t command);
/// A command with an integer argument: 0x3B + uint16 LE for value >= 0, 0x1B + |value| for
/// value < 0. The magnitude saturates at 65535 (callers clamp to meaningful ranges first).
std::vector<std::uint8_t> encodeCommand(std::uint8_t command, int value);
/// A command with a string argument: 0x2B, length byte N, N bytes (no NUL).
/// @throws std::length_error when text.size() > kMaxStringArg.
std::vector<std::uint8_t> encodeCommandString(std::uint8_t command, std::string_view text);

/// A decoded command argument (robot side): what followed the command byte.
struct CommandArg {
  enum class Kind { kNone, kInt, kString, kOther };
  Kind kind = Kind::kNone;
  int value = 0;     ///< kInt: signed value per the sign-magnitude rule
  std::string text;  ///< kString: the N bytes
};

/// Decodes the argument of a client command, leniently (docs/arcos.md, "Arguments"): a bare 0x3B
/// with no value (SETO as ROS p2os sends it) is kNone; a truncated int or string is kOther.
CommandArg decodeArg(const Packet& packet);

/// Statistics of a PacketReceiver.
struct ReceiverStats {
  std::size_t packets = 0;            ///< valid packets delivered
  std::size_t checksum_failures = 0;  ///< framed candidates dropped for a bad checksum
  std::size_t bytes_skipped = 0;      ///< bytes discarded while hunting for FA FB
  /// Times framing was lost (bytes skipped or a candidate dropped after a good packet, or
  /// before the first one) and hunting began; one per episode, however many bytes it took.
  std::size_t resyncs = 0;
};

/// Streaming receiver: feed it whatever the port returns (any chunking); it emits complete
/// packets whose checksum matches. Resynchronisation: bytes before `FA FB` are skipped; a
/// candidate whose checksum fails is dropped and the scan resumes one byte after its header,
/// so a corrupted byte count cannot swallow the packets that follow (a later valid packet
/// already in the buffer wins over an earlier incomplete candidate). Memory is bounded
/// (about 2 packets). Not thread-safe; real-time safe apart from vector growth.
class PacketReceiver {
 public:
  /// Appends bytes and moves every complete valid packet to `out` (appended, in order).
  void feed(const std::uint8_t* bytes, std::size_t n, std::vector<Packet>& out);
  /// Forgets any partial packet (e.g. after reopening the port). Keeps the statistics.
  void reset() { buffer_.clear(); }
  /// Counters since construction.
  const ReceiverStats& stats() const { return stats_; }
  /// Bytes currently held as a partial packet.
  std::size_t pending() const { return buffer_.size(); }

 private:
  void process(std::vector<Packet>& out);
  /// True when a complete packet with a valid checksum starts at buffer_[pos].
  bool validAt(std::size_t pos) const;
  void emitAt(std::size_t pos, std::vector<Packet>& out);
  /// Drops the first n bytes of the buffer as not part of any packet.
  void skip(std::size_t n);

  std::vector<std::uint8_t> buffer_;
  ReceiverStats stats_;
  bool in_sync_ = true;  ///< false from a skip until the next valid packet
};

}  // namespace p3dx::arcos
