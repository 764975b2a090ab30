#include "p3dx/telemetry/log_file.hpp"

#include "p3dx/telemetry/messages.hpp"

#include <stdio.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace p3dx::telemetry {

namespace {

void putU32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) {
    p[i] = static_cast<std::uint8_t>(v & 0xFFu);
    v >>= 8;
  }
}

void putI64(std::uint8_t* p, std::int64_t value) {
  auto v = static_cast<std::uint64_t>(value);
  for (int i = 7; i >= 0; --i) {
    p[i] = static_cast<std::uint8_t>(v & 0xFFu);
    v >>= 8;
  }
}

std::uint32_t getU32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | p[i];
  return v;
}

std::int64_t getI64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<std::int64_t>(v);
}

/// True when the bytes start with the fingerprint of a p3dx type and hold its utime.
bool p3dxMessage(const void* data, std::size_t size) {
  if (size < 16) return false;
  const std::int64_t fp = fingerprintOf(data, size);
  return fp == p3dx::state_t::getHash() || fp == p3dx::sonar_t::getHash() ||
         fp == p3dx::plan_t::getHash() || fp == p3dx::status_t::getHash() ||
         fp == p3dx::reply_t::getHash() || fp == p3dx::avoidance_t::getHash() ||
         fp == p3dx::sim_truth_t::getHash() || fp == p3dx::particles_t::getHash();
}

}  // namespace

namespace {

io::AtomicWriter createLog(const std::string& path) {
  try {
    return io::AtomicWriter(path);
  } catch (const io::FileError& e) {
    throw std::runtime_error(std::string("cannot create log file ") + e.what());
  }
}

}  // namespace

LogWriter::LogWriter(const std::string& path) : file_(createLog(path)), header_(kLogHeaderSize) {}

LogWriter::~LogWriter() {
  close();
}

bool LogWriter::write(std::int64_t timestamp_us, const std::string& channel, const void* data,
                      std::size_t size) {
  if (closed_ || channel.size() > kLogMaxChannelLength || size > kLogMaxDataLength) return false;
  std::uint8_t* h = header_.data();
  putU32(h, kLogSyncWord);
  putI64(h + 4, next_event_);
  putI64(h + 12, timestamp_us);
  putU32(h + 20, static_cast<std::uint32_t>(channel.size()));
  putU32(h + 24, static_cast<std::uint32_t>(size));
  if (!file_.write(h, kLogHeaderSize) || !file_.write(channel.data(), channel.size())) return false;
  if (size > 0 && !file_.write(data, size)) return false;
  ++next_event_;
  return true;
}

bool LogWriter::flush() {
  return !closed_ && file_.flush();
}

bool LogWriter::close() {
  if (closed_) return close_error_.empty();
  closed_ = true;
  try {
    file_.commit();
  } catch (const std::exception& e) {
    close_error_ = e.what();
  }
  return close_error_.empty();
}

const std::string& LogWriter::error() const noexcept {
  return close_error_.empty() ? file_.error() : close_error_;
}

LogReader::LogReader(const std::string& path) {
  io::Fd fd;
  try {
    fd = io::openRegularFile(path);
  } catch (const io::FileError& e) {
    throw std::runtime_error(std::string("cannot open log file ") + e.what());
  }
  file_ = ::fdopen(fd.get(), "rb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot open log file '" + path + "': " + std::strerror(errno));
  }
  fd.release();
}

LogReader::~LogReader() {
  if (file_ != nullptr) std::fclose(file_);
}

LogStatus LogReader::fail(LogStatus status, std::string message) {
  sticky_ = status;
  error_ = std::move(message);
  return status;
}

LogStatus LogReader::next(LogEvent& event) {
  if (sticky_ != LogStatus::kOk) return sticky_;
  std::uint8_t h[kLogHeaderSize];
  const std::size_t got = std::fread(h, 1, kLogHeaderSize, file_);
  if (got == 0 && std::feof(file_)) {
    sticky_ = LogStatus::kEnd;
    return sticky_;
  }
  const std::string at = " at byte " + std::to_string(offset_);
  if (got < 4) {
    return fail(LogStatus::kTruncated, "log truncated inside an event header" + at);
  }
  const std::uint32_t sync = getU32(h);
  if (sync != kLogSyncWord) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "0x%08X", static_cast<unsigned>(sync));
    return fail(LogStatus::kCorrupt,
                std::string("log corrupt: bad sync word ") + buf + at + " (not an LCM log?)");
  }
  if (got < kLogHeaderSize) {
    return fail(LogStatus::kTruncated, "log truncated inside an event header" + at);
  }
  const std::uint32_t channel_len = getU32(h + 20);
  const std::uint32_t data_len = getU32(h + 24);
  if (channel_len == 0 || channel_len > kLogMaxChannelLength) {
    return fail(LogStatus::kCorrupt,
                "log corrupt: impossible channel length " + std::to_string(channel_len) + at);
  }
  if (data_len > kLogMaxDataLength) {
    return fail(LogStatus::kCorrupt,
                "log corrupt: impossible message length " + std::to_string(data_len) + at);
  }
  event.event_number = getI64(h + 4);
  event.timestamp_us = getI64(h + 12);
  // Each length is checked against what the file holds before it is allocated: a 40-byte file
  // declaring a 256 MiB message must not cost 256 MiB.
  struct stat st {};
  if (::fstat(::fileno(file_), &st) != 0) {
    return fail(LogStatus::kTruncated, std::string("log unreadable: ") + std::strerror(errno) + at);
  }
  const std::int64_t left =
      static_cast<std::int64_t>(st.st_size) - offset_ - static_cast<std::int64_t>(kLogHeaderSize);
  const auto truncated = [&](const std::string& where, std::int64_t declared, std::int64_t held) {
    return fail(LogStatus::kTruncated,
                "log truncated inside event " + std::to_string(event.event_number) + where + " (" +
                    std::to_string(declared) + " bytes declared, " +
                    std::to_string(held < 0 ? 0 : held) + " in the file)" + at);
  };
  if (channel_len > left) return truncated("", channel_len, left);
  event.channel.resize(channel_len);
  if (std::fread(event.channel.data(), 1, channel_len, file_) != channel_len) {
    return truncated("", channel_len, 0);
  }
  const std::string on = " on channel '" + std::string(event.channel.c_str()) + "'";
  if (data_len > left - channel_len) return truncated(on, data_len, left - channel_len);
  event.data.resize(data_len);
  if (data_len > 0 && std::fread(event.data.data(), 1, data_len, file_) != data_len) {
    return truncated(on, data_len, 0);
  }
  offset_ += static_cast<std::int64_t>(kLogHeaderSize + channel_len + data_len);
  return LogStatus::kOk;
}

LogPublisher::LogPublisher(const std::string& path, LogStamp stamp, ClockUs clock_us)
    : writer_(path),
      stamp_(stamp),
      clock_us_(clock_us ? std::move(clock_us) : ClockUs(&wallClockUs)) {}

bool LogPublisher::publish(const std::string& channel, const void* data, std::size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::int64_t t_us = 0;
  if (stamp_ == LogStamp::kMessageUtime && p3dxMessage(data, size)) {
    t_us = getI64(static_cast<const std::uint8_t*>(data) + 8);
  } else {
    t_us = clock_us_();
  }
  return writer_.write(t_us, channel, data, size);
}

std::int64_t messageUtime(const void* data, std::size_t size, std::int64_t fallback) noexcept {
  if (!p3dxMessage(data, size)) return fallback;
  return getI64(static_cast<const std::uint8_t*>(data) + 8);
}

bool LogPublisher::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_.flush();
}

bool LogPublisher::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_.close();
}

std::string LogPublisher::error() {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_.error();
}

std::int64_t wallClockUs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace p3dx::telemetry
