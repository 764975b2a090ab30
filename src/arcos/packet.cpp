#include "p3dx/arcos/packet.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace p3dx::arcos {

std::uint16_t checksum(const std::uint8_t* bytes, std::size_t n) {
  std::uint32_t c = 0;
  std::size_t i = 0;
  for (; i + 1 < n; i += 2) {
    c += (static_cast<std::uint32_t>(bytes[i]) << 8) | bytes[i + 1];
    c &= 0xFFFF;
  }
  if (i < n) c ^= bytes[i];
  return static_cast<std::uint16_t>(c);
}

std::vector<std::uint8_t> encodePacket(std::uint8_t type, const std::uint8_t* data, std::size_t n) {
  if (n + 1 > kMaxPayload) {
    throw std::length_error("ARCOS packet data of " + std::to_string(n) +
                            " bytes exceeds the maximum of " + std::to_string(kMaxPayload - 1));
  }
  std::vector<std::uint8_t> out;
  out.reserve(n + 6);
  out.push_back(kHeader0);
  out.push_back(kHeader1);
  out.push_back(static_cast<std::uint8_t>(n + 3));
  out.push_back(type);
  out.insert(out.end(), data, data + n);
  const std::uint16_t c = checksum(out.data() + 3, n + 1);
  out.push_back(static_cast<std::uint8_t>(c >> 8));
  out.push_back(static_cast<std::uint8_t>(c & 0xFF));
  return out;
}

std::vector<std::uint8_t> encodePacket(const Packet& packet) {
  return encodePacket(packet.type, packet.data.data(), packet.data.size());
}

std::vector<std::uint8_t> encodeCommand(std::uint8_t command) {
  return encodePacket(command, nullptr, 0);
}

std::vector<std::uint8_t> encodeCommand(std::uint8_t command, int value) {
  const long magnitude = std::min(std::labs(static_cast<long>(value)), 65535L);
  const std::uint8_t arg[3] = {value < 0 ? kArgNegInt : kArgInt,
                               static_cast<std::uint8_t>(magnitude & 0xFF),
                               static_cast<std::uint8_t>((magnitude >> 8) & 0xFF)};
  return encodePacket(command, arg, sizeof(arg));
}

std::vector<std::uint8_t> encodeCommandString(std::uint8_t command, std::string_view text) {
  if (text.size() > kMaxStringArg) {
    throw std::length_error("ARCOS string argument of " + std::to_string(text.size()) +
                            " bytes exceeds " + std::to_string(kMaxStringArg));
  }
  std::vector<std::uint8_t> arg;
  arg.reserve(text.size() + 2);
  arg.push_back(kArgString);
  arg.push_back(static_cast<std::uint8_t>(text.size()));
  arg.insert(arg.end(), text.begin(), text.end());
  return encodePacket(command, arg.data(), arg.size());
}

CommandArg decodeArg(const Packet& packet) {
  CommandArg arg;
  const auto& d = packet.data;
  if (d.empty()) return arg;
  if (d[0] == kArgInt || d[0] == kArgNegInt) {
    if (d.size() == 1) return arg;  // bare type byte (ROS p2os SETO)
    if (d.size() < 3) {
      arg.kind = CommandArg::Kind::kOther;
      return arg;
    }
    const int u = d[1] | (d[2] << 8);
    arg.kind = CommandArg::Kind::kInt;
    arg.value = d[0] == kArgNegInt ? -u : u;
    return arg;
  }
  if (d[0] == kArgString) {
    if (d.size() < 2 || d.size() < 2u + d[1]) {
      arg.kind = CommandArg::Kind::kOther;
      return arg;
    }
    arg.kind = CommandArg::Kind::kString;
    arg.text.assign(d.begin() + 2, d.begin() + 2 + d[1]);
    return arg;
  }
  arg.kind = CommandArg::Kind::kOther;
  return arg;
}

void PacketReceiver::feed(const std::uint8_t* bytes, std::size_t n, std::vector<Packet>& out) {
  // Feed in slices so the buffer (and the look-ahead work) stays bounded.
  constexpr std::size_t kSlice = 64;
  while (n > 0) {
    const std::size_t k = std::min(n, kSlice);
    buffer_.insert(buffer_.end(), bytes, bytes + k);
    bytes += k;
    n -= k;
    process(out);
  }
}

bool PacketReceiver::validAt(std::size_t pos) const {
  if (pos + 3 > buffer_.size()) return false;
  if (buffer_[pos] != kHeader0 || buffer_[pos + 1] != kHeader1) return false;
  const std::size_t count = buffer_[pos + 2];
  if (count < kMinCount || pos + 3 + count > buffer_.size()) return false;
  const std::uint16_t c = checksum(&buffer_[pos + 3], count - 2);
  return buffer_[pos + 3 + count - 2] == (c >> 8) && buffer_[pos + 3 + count - 1] == (c & 0xFF);
}

void PacketReceiver::emitAt(std::size_t pos, std::vector<Packet>& out) {
  const std::size_t count = buffer_[pos + 2];
  Packet p;
  p.type = buffer_[pos + 3];
  p.data.assign(buffer_.begin() + static_cast<long>(pos) + 4,
                buffer_.begin() + static_cast<long>(pos + 3 + count - 2));
  out.push_back(std::move(p));
  ++stats_.packets;
  in_sync_ = true;
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(pos + 3 + count));
}

void PacketReceiver::skip(std::size_t n) {
  if (n == 0) return;
  if (in_sync_) ++stats_.resyncs;
  in_sync_ = false;
  stats_.bytes_skipped += n;
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(n));
}

void PacketReceiver::process(std::vector<Packet>& out) {
  for (;;) {
    // Skip to the next header.
    std::size_t start = 0;
    while (start < buffer_.size() &&
           !(buffer_[start] == kHeader0 &&
             (start + 1 == buffer_.size() || buffer_[start + 1] == kHeader1))) {
      ++start;
    }
    skip(start);
    if (buffer_.size() < 3) return;
    const std::size_t count = buffer_[2];
    if (count < kMinCount) {  // impossible count: not a real header
      skip(1);
      continue;
    }
    if (3 + count <= buffer_.size()) {
      if (validAt(0)) {
        emitAt(0, out);
      } else {
        ++stats_.checksum_failures;
        skip(1);  // rescan right after this header
      }
      continue;
    }
    // Incomplete candidate: if a complete valid packet already follows inside the buffer, the
    // candidate's count byte was corrupted; drop the candidate and deliver what follows.
    bool later = false;
    for (std::size_t q = 1; q + 3 <= buffer_.size(); ++q) {
      if (buffer_[q] == kHeader0 && buffer_[q + 1] == kHeader1 && validAt(q)) {
        ++stats_.checksum_failures;
        skip(q);
        later = true;
        break;
      }
    }
    if (!later) return;  // wait for more bytes
  }
}

}  // namespace p3dx::arcos
