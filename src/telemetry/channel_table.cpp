#include "p3dx/telemetry/channel_table.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "p3dx/telemetry/message_json.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace p3dx::telemetry {

namespace {

std::string typeOf(const void* data, std::size_t size) {
  if (const char* name = p3dxTypeName(data, size)) return name;
  if (size < 8) return "foreign (short)";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "foreign 0x%016llx",
                static_cast<unsigned long long>(fingerprintOf(data, size)));
  return buf;
}

/// @p json with every non-integer number shortened to 6 significant digits, for display.
std::string shortenNumbers(const std::string& json) {
  std::string out;
  std::size_t i = 0;
  bool in_string = false;
  while (i < json.size()) {
    const char c = json[i];
    if (c == '"' && (i == 0 || json[i - 1] != '\\')) in_string = !in_string;
    const bool starts_number = !in_string && (c == '-' || (c >= '0' && c <= '9'));
    if (!starts_number) {
      out += c;
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < json.size() && std::strchr("-+.eE0123456789", json[j]) != nullptr) ++j;
    const std::string token = json.substr(i, j - i);
    if (token.find_first_of(".eE") == std::string::npos) {
      out += token;
    } else {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.6g", std::strtod(token.c_str(), nullptr));
      out += buf;
    }
    i = j;
  }
  return out;
}

}  // namespace

void ChannelTable::add(const std::string& channel, std::int64_t t_us, const void* data,
                       std::size_t size) {
  ChannelStats& s = channels_[channel];
  if (s.count == 0) s.first_us = t_us;
  s.type = typeOf(data, size);
  ++s.count;
  s.bytes += size;
  s.last_us = t_us;
  const auto* p = static_cast<const std::uint8_t*>(data);
  s.latest.assign(p, p + size);
  if (p3dxTypeName(data, size) != nullptr) {
    DecodedMessage decoded;
    if (!decodeFields(data, size, decoded)) ++s.decode_errors;
  }
  s.window.emplace_back(t_us, size);
  while (!s.window.empty() && s.window.front().first < t_us - kWindowUs) s.window.pop_front();
}

std::vector<std::string> ChannelTable::names() const {
  std::vector<std::string> out;
  for (const auto& [name, stats] : channels_) out.push_back(name);
  return out;
}

const ChannelStats* ChannelTable::find(const std::string& channel) const {
  const auto it = channels_.find(channel);
  return it == channels_.end() ? nullptr : &it->second;
}

ChannelRate ChannelTable::liveRate(const std::string& channel, std::int64_t now_us) const {
  ChannelRate r;
  const ChannelStats* s = find(channel);
  if (s == nullptr) return r;
  std::size_t n = 0;
  std::size_t bytes = 0;
  for (const auto& [t, size] : s->window) {
    if (t >= now_us - kWindowUs) {
      ++n;
      bytes += size;
    }
  }
  const double window_s = static_cast<double>(kWindowUs) * 1e-6;
  r.hz = static_cast<double>(n) / window_s;
  r.bytes_per_s = static_cast<double>(bytes) / window_s;
  return r;
}

ChannelRate ChannelTable::averageRate(const std::string& channel) const {
  ChannelRate r;
  const ChannelStats* s = find(channel);
  if (s == nullptr || s->count < 2 || s->last_us <= s->first_us) return r;
  const double span_s = static_cast<double>(s->last_us - s->first_us) * 1e-6;
  r.hz = static_cast<double>(s->count - 1) / span_s;
  r.bytes_per_s = static_cast<double>(s->bytes) *
                  (static_cast<double>(s->count - 1) / static_cast<double>(s->count)) / span_s;
  return r;
}

std::string ChannelTable::renderTable(const std::string& selected, bool live,
                                      std::int64_t now_us) const {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "  %-24s %-26s %9s %10s %12s\n", "CHANNEL", "TYPE", "COUNT",
                "RATE(Hz)", "BW(KiB/s)");
  out += line;
  for (const auto& [name, s] : channels_) {
    const ChannelRate r = live ? liveRate(name, now_us) : averageRate(name);
    std::string type = s.type;
    if (s.decode_errors > 0) type += " (bad)";
    // Channel names come from the network: no control character reaches the terminal.
    std::snprintf(line, sizeof(line), "%c %-24s %-26s %9llu %10.2f %12.2f\n",
                  name == selected ? '>' : ' ', telemetry::printable(name).c_str(), type.c_str(),
                  static_cast<unsigned long long>(s.count), r.hz, r.bytes_per_s / 1024.0);
    out += line;
  }
  if (channels_.empty()) out += "  (no messages yet)\n";
  return out;
}

std::string ChannelTable::renderLatest(const std::string& channel, int width) const {
  const ChannelStats* s = find(channel);
  if (s == nullptr) return "";
  std::string out = "-- " + printable(channel) + " (" + s->type + "), latest of " +
                    std::to_string(s->count) + " --\n";
  DecodedMessage decoded;
  if (!decodeFields(s->latest.data(), s->latest.size(), decoded)) {
    out += p3dxTypeName(s->latest.data(), s->latest.size()) != nullptr
               ? "  (does not decode: malformed message)\n"
               : "  (not a p3dx type: " + std::to_string(s->latest.size()) + " bytes)\n";
    return out;
  }
  // Two columns of "name value" cells when they fit.
  const std::size_t cell = 34;
  const std::size_t columns = width >= 2 * static_cast<int>(cell) + 2 ? 2 : 1;
  std::size_t col = 0;
  const std::size_t short_max = cell - 20;
  const std::size_t long_max = static_cast<std::size_t>(width > 40 ? width - 21 : 19);
  for (const auto& field : decoded.fields) {
    const telemetry::DecodedField f{field.name, shortenNumbers(field.json)};
    std::string text = "  " + f.name;
    text.resize(20, ' ');
    if (columns == 2 && f.json.size() <= short_max) {
      text += f.json;
      text.resize(cell, ' ');
      out += text;
      if (++col == columns) {
        out += '\n';
        col = 0;
      }
      continue;
    }
    if (col != 0) out += '\n';
    col = 0;
    text += f.json.size() > long_max ? f.json.substr(0, long_max - 3) + "..." : f.json;
    out += text + '\n';
  }
  if (col != 0) out += '\n';
  return out;
}

ChannelFilter::ChannelFilter(const std::string& pattern) {
  const std::string anchored = "^(" + pattern + ")$";
  const int rc = regcomp(&regex_, anchored.c_str(), REG_EXTENDED | REG_NOSUB);
  if (rc != 0) {
    char buf[256];
    regerror(rc, &regex_, buf, sizeof(buf));
    throw std::invalid_argument("bad regex '" + pattern + "': " + buf);
  }
}

ChannelFilter::~ChannelFilter() {
  regfree(&regex_);
}

bool ChannelFilter::matches(const std::string& channel) const {
  return regexec(&regex_, channel.c_str(), 0, nullptr, 0) == 0;
}

}  // namespace p3dx::telemetry
