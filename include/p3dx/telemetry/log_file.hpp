#pragma once
/// @file
/// The LCM log file format, as written by `lcm-logger` and read by `lcm-logplayer`: per event a
/// big-endian header — sync word 0xEDA1DA01 (u32), event number (i64), timestamp in us (i64),
/// channel length (u32), data length (u32) — then the channel name and the message bytes.
/// LogWriter and LogPublisher write it (the daemon's `--record FILE`); LogReader reads it and
/// tells a clean end from a truncated or corrupt file.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "p3dx/io/files.hpp"
#include "p3dx/telemetry/publisher.hpp"

namespace p3dx::telemetry {

/// The sync word that starts every event of an LCM log.
inline constexpr std::uint32_t kLogSyncWord = 0xEDA1DA01u;
/// Size of an event header, bytes.
inline constexpr std::size_t kLogHeaderSize = 28;
/// Largest channel name accepted by the reader, bytes (LCM limits channels to 63).
inline constexpr std::uint32_t kLogMaxChannelLength = 1024;
/// Largest message accepted by the reader, bytes.
inline constexpr std::uint32_t kLogMaxDataLength = 256u * 1024u * 1024u;

/// One event of an LCM log.
struct LogEvent {
  std::int64_t event_number = 0;   ///< sequence number in the file
  std::int64_t timestamp_us = 0;   ///< when it was received / written, us (wall clock usually)
  std::string channel;             ///< channel name
  std::vector<std::uint8_t> data;  ///< the encoded message
};

/// Appends events to an LCM log file. Not thread-safe (LogPublisher adds a lock).
/// The events go to a temporary beside @p path, renamed onto it by close() (or the destructor)
/// once every write succeeded (io::AtomicWriter): a full disk never leaves a half log where a
/// good one was.
class LogWriter {
 public:
  /// Creates the temporary of @p path. Throws std::runtime_error naming the path on failure.
  explicit LogWriter(const std::string& path);
  /// close() unless already closed; errors are then only in error().
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  /// Writes one event with the next event number. Returns false on a write error (the first
  /// one stays in error(); later writes are refused).
  bool write(std::int64_t timestamp_us, const std::string& channel, const void* data,
             std::size_t size);

  /// Flushes buffered events to the file. Returns false on a write error.
  bool flush();

  /// Flushes, fsyncs and puts the file in place. Returns false (see error()) when any write
  /// failed: then the target is left as it was.
  bool close();

  /// The first write error, "<path>: <what>"; empty while all went well.
  const std::string& error() const noexcept;

  /// Number of events written.
  std::int64_t count() const noexcept { return next_event_; }

 private:
  io::AtomicWriter file_;
  bool closed_ = false;
  std::string close_error_;
  std::int64_t next_event_ = 0;
  std::vector<std::uint8_t> header_;
};

/// Outcome of LogReader::next().
enum class LogStatus {
  kOk,         ///< an event was read
  kEnd,        ///< clean end of file after the last complete event
  kTruncated,  ///< the file ends inside an event (a header or its payload is cut short)
  kCorrupt,    ///< a bad sync word or an impossible length (see LogReader::error())
};

/// Reads the events of an LCM log file in order. Never throws after construction.
class LogReader {
 public:
  /// Opens @p path. Throws std::runtime_error naming the path when it cannot be opened or is
  /// not a regular file (a FIFO or device is refused without blocking).
  explicit LogReader(const std::string& path);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  /// Reads the next event into @p event. On kTruncated / kCorrupt, error() says what and where
  /// (byte offset); further calls return the same status.
  LogStatus next(LogEvent& event);

  /// Description of the last kTruncated / kCorrupt, with the byte offset; empty otherwise.
  const std::string& error() const noexcept { return error_; }

  /// Byte offset of the next event.
  std::int64_t offset() const noexcept { return offset_; }

 private:
  LogStatus fail(LogStatus status, std::string message);

  std::FILE* file_ = nullptr;
  std::int64_t offset_ = 0;
  LogStatus sticky_ = LogStatus::kOk;
  std::string error_;
};

/// How LogPublisher stamps its events.
enum class LogStamp {
  kClock,         ///< the clock given (default the wall clock, as lcm-logger does)
  kMessageUtime,  ///< the message's own utime field for p3dx types (the clock for others):
                  ///< deterministic, and simulated time in a fast simulation
};

/// A Publisher that records every message into an LCM log file (the daemon's `--record FILE`):
/// the file reads back with lcm-logplayer, lcm-spy, p3spy --log and p3report.
class LogPublisher final : public Publisher {
 public:
  /// Clock giving the timestamp of each event, us. Called from the publishing thread.
  using ClockUs = std::function<std::int64_t()>;

  /// Creates @p path. Events are stamped as @p stamp says; @p clock_us defaults to
  /// wallClockUs(). Throws std::runtime_error naming the path on failure.
  explicit LogPublisher(const std::string& path, LogStamp stamp = LogStamp::kClock,
                        ClockUs clock_us = {});

  /// Writes one event (thread-safe). Returns false on a write error.
  bool publish(const std::string& channel, const void* data, std::size_t size) override;
  using Publisher::publish;

  /// Flushes to the file. Returns false on a write error.
  bool flush();

  /// Puts the complete log in place (LogWriter::close). Returns false on any write error,
  /// described by error().
  bool close();
  std::string error();

 private:
  std::mutex mutex_;
  LogWriter writer_;
  LogStamp stamp_;
  ClockUs clock_us_;
};

/// The utime field of an encoded p3dx message (every p3dx type starts with it); @p fallback
/// when the bytes are not a p3dx type.
std::int64_t messageUtime(const void* data, std::size_t size, std::int64_t fallback) noexcept;

/// Microseconds since the Unix epoch (CLOCK_REALTIME), as LCM timestamps are.
std::int64_t wallClockUs() noexcept;

}  // namespace p3dx::telemetry
