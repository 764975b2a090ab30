#pragma once
/// @file
/// What p3spy shows of the channels: per-channel statistics (type by fingerprint, count, rate,
/// bandwidth) and the latest message, rendered as a text table.

#include <regex.h>

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace p3dx::telemetry {

/// Statistics of one channel.
struct ChannelStats {
  std::string type;                  ///< "p3dx.state_t", or "foreign 0x...": not one of ours
  std::uint64_t count = 0;           ///< messages seen
  std::uint64_t bytes = 0;           ///< payload bytes seen
  std::uint64_t decode_errors = 0;   ///< messages with our fingerprint that did not decode
  std::int64_t first_us = 0;         ///< timestamp of the first message, us
  std::int64_t last_us = 0;          ///< timestamp of the latest message, us
  std::vector<std::uint8_t> latest;  ///< the latest message
  std::deque<std::pair<std::int64_t, std::size_t>> window;  ///< recent (time, size), live rates
};

/// Rate and bandwidth of a channel.
struct ChannelRate {
  double hz = 0.0;           ///< messages per second
  double bytes_per_s = 0.0;  ///< payload bytes per second
};

/// The channels seen so far, sorted by name.
class ChannelTable {
 public:
  /// Window over which live rates are measured, us.
  static constexpr std::int64_t kWindowUs = 2000000;

  /// Accounts one message received at @p t_us on @p channel.
  void add(const std::string& channel, std::int64_t t_us, const void* data, std::size_t size);

  /// Channel names, sorted.
  std::vector<std::string> names() const;

  /// Statistics of @p channel; nullptr when never seen.
  const ChannelStats* find(const std::string& channel) const;

  /// Live rate: over the last kWindowUs before @p now_us.
  ChannelRate liveRate(const std::string& channel, std::int64_t now_us) const;

  /// Whole-recording rate: (count - 1) over the span from the first to the last message.
  ChannelRate averageRate(const std::string& channel) const;

  /// The table, one line a channel; @p selected (may be empty) is marked with '>'; rates are
  /// live at @p now_us when @p live, else averages.
  std::string renderTable(const std::string& selected, bool live, std::int64_t now_us) const;

  /// The latest decoded fields of @p channel, at most @p width columns a line.
  std::string renderLatest(const std::string& channel, int width) const;

 private:
  std::map<std::string, ChannelStats> channels_;
};

/// A channel filter: a POSIX extended regex matched against the whole channel name, as LCM
/// subscriptions are. (POSIX regex rather than std::regex: GCC 12's <regex> trips
/// -Wmaybe-uninitialized under the sanitizers.)
class ChannelFilter {
 public:
  /// @throws std::invalid_argument naming @p pattern when it does not compile.
  explicit ChannelFilter(const std::string& pattern);
  ~ChannelFilter();
  ChannelFilter(const ChannelFilter&) = delete;
  ChannelFilter& operator=(const ChannelFilter&) = delete;
  /// True when @p channel matches the whole pattern.
  bool matches(const std::string& channel) const;

 private:
  regex_t regex_{};
};

}  // namespace p3dx::telemetry
