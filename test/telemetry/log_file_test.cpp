#include "p3dx/telemetry/log_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <fstream>

#include "p3dx/telemetry/messages.hpp"

namespace p3dx::telemetry {
namespace {

std::string tempPath(const std::string& name) {
  return testing::TempDir() + "/p3dx_log_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<std::uint8_t> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const std::string& path, const std::vector<std::uint8_t>& bytes, std::size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(n));
}

std::string writeThreeEvents(const std::string& name) {
  const std::string path = tempPath(name);
  LogWriter writer(path);
  p3dx::state_t state{};
  state.utime = 10;
  state.e_y = 0.25;
  EXPECT_TRUE(writer.write(100, "P3DX_STATE", encode(state).data(), encode(state).size()));
  p3dx::status_t status{};
  status.fault = "x";
  const auto bytes = encode(status);
  EXPECT_TRUE(writer.write(200, "P3DX_STATUS", bytes.data(), bytes.size()));
  const std::uint8_t foreign[3] = {1, 2, 3};
  EXPECT_TRUE(writer.write(300, "OTHER", foreign, sizeof(foreign)));
  EXPECT_TRUE(writer.flush());
  EXPECT_EQ(writer.count(), 3);
  return path;
}

TEST(LogFile, WriterThenReaderRoundTrips) {
  const std::string path = writeThreeEvents("roundtrip");
  LogReader reader(path);
  LogEvent e;
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(e.event_number, 0);
  EXPECT_EQ(e.timestamp_us, 100);
  EXPECT_EQ(e.channel, "P3DX_STATE");
  p3dx::state_t state{};
  ASSERT_TRUE(decode(e.data, state));
  EXPECT_EQ(state.utime, 10);
  EXPECT_EQ(state.e_y, 0.25);
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(e.channel, "P3DX_STATUS");
  EXPECT_EQ(e.event_number, 1);
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(e.channel, "OTHER");
  EXPECT_EQ(e.data, (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_EQ(reader.next(e), LogStatus::kEnd);
  EXPECT_EQ(reader.next(e), LogStatus::kEnd);
  EXPECT_TRUE(reader.error().empty());
  std::remove(path.c_str());
}

TEST(LogFile, LiblcmReadsWhatWeWrite) {
  const std::string path = writeThreeEvents("liblcm_reads");
  lcm::LogFile log(path, "r");
  ASSERT_TRUE(log.good());
  const lcm::LogEvent* e = log.readNextEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->channel, "P3DX_STATE");
  EXPECT_EQ(e->timestamp, 100);
  p3dx::state_t state{};
  ASSERT_TRUE(decode(e->data, static_cast<std::size_t>(e->datalen), state));
  EXPECT_EQ(state.e_y, 0.25);
  ASSERT_NE(log.readNextEvent(), nullptr);
  e = log.readNextEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->channel, "OTHER");
  EXPECT_EQ(log.readNextEvent(), nullptr);
  std::remove(path.c_str());
}

TEST(LogFile, WeReadWhatLiblcmWrites) {
  const std::string path = tempPath("liblcm_writes");
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    p3dx::sonar_t sonar{};
    sonar.range[3] = 1.25;
    auto bytes = encode(sonar);
    lcm::LogEvent e{};
    e.eventnum = 0;
    e.timestamp = 555;
    e.channel = "P3DX_SONAR";
    e.datalen = static_cast<int32_t>(bytes.size());
    e.data = bytes.data();
    ASSERT_EQ(log.writeEvent(&e), 0);
  }
  LogReader reader(path);
  LogEvent e;
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(e.channel, "P3DX_SONAR");
  EXPECT_EQ(e.timestamp_us, 555);
  p3dx::sonar_t sonar{};
  ASSERT_TRUE(decode(e.data, sonar));
  EXPECT_EQ(sonar.range[3], 1.25);
  EXPECT_EQ(reader.next(e), LogStatus::kEnd);
  std::remove(path.c_str());
}

TEST(LogFile, TruncatedPayloadIsReportedAfterTheCompleteEvents) {
  const std::string path = writeThreeEvents("truncated");
  const auto bytes = readAll(path);
  writeAll(path, bytes, bytes.size() - 2);
  LogReader reader(path);
  LogEvent e;
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(reader.next(e), LogStatus::kTruncated);
  EXPECT_NE(reader.error().find("truncated"), std::string::npos) << reader.error();
  EXPECT_NE(reader.error().find("OTHER"), std::string::npos) << reader.error();
  EXPECT_EQ(reader.next(e), LogStatus::kTruncated);  // sticky
  std::remove(path.c_str());
}

TEST(LogFile, TruncatedHeaderIsReported) {
  const std::string path = writeThreeEvents("truncated_header");
  const auto bytes = readAll(path);
  LogReader probe(path);
  LogEvent e;
  ASSERT_EQ(probe.next(e), LogStatus::kOk);
  const auto first = static_cast<std::size_t>(probe.offset());
  writeAll(path, bytes, first + 10);  // the second header is cut
  LogReader reader(path);
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(reader.next(e), LogStatus::kTruncated);
  EXPECT_NE(reader.error().find("at byte " + std::to_string(first)), std::string::npos)
      << reader.error();
  std::remove(path.c_str());
}

TEST(LogFile, BadSyncWordIsCorrupt) {
  const std::string path = writeThreeEvents("corrupt");
  auto bytes = readAll(path);
  LogReader probe(path);
  LogEvent e;
  ASSERT_EQ(probe.next(e), LogStatus::kOk);
  bytes[static_cast<std::size_t>(probe.offset())] ^= 0xFF;
  writeAll(path, bytes, bytes.size());
  LogReader reader(path);
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(reader.next(e), LogStatus::kCorrupt);
  EXPECT_NE(reader.error().find("sync"), std::string::npos) << reader.error();
  std::remove(path.c_str());
}

TEST(LogFile, ImpossibleLengthIsCorrupt) {
  const std::string path = writeThreeEvents("badlen");
  auto bytes = readAll(path);
  bytes[24] = 0x7F;  // data length of the first event: ~2 GB
  writeAll(path, bytes, bytes.size());
  LogReader reader(path);
  LogEvent e;
  EXPECT_EQ(reader.next(e), LogStatus::kCorrupt);
  EXPECT_NE(reader.error().find("length"), std::string::npos) << reader.error();
  std::remove(path.c_str());
}

// A header declaring a 200 MiB message (under kLogMaxDataLength) in a file of a few bytes:
// the reader allocated the declared length before noticing the file was shorter.
TEST(LogFile, ALengthBeyondTheFileIsTruncatedWithoutAllocatingIt) {
  const std::string path = writeThreeEvents("beyond");
  auto bytes = readAll(path);
  bytes[24] = 0x0C;  // data length of the first event: 0x0C0000xx, about 200 MiB
  bytes[25] = 0x80;
  writeAll(path, bytes, bytes.size());
  LogReader reader(path);
  LogEvent e;
  EXPECT_EQ(reader.next(e), LogStatus::kTruncated);
  EXPECT_NE(reader.error().find("truncated inside event 0"), std::string::npos) << reader.error();
  EXPECT_NE(reader.error().find("at byte 0"), std::string::npos) << reader.error();
  EXPECT_LT(e.data.capacity() + e.channel.capacity(), std::size_t{1} << 20);
  std::remove(path.c_str());
}

TEST(LogFile, MissingFilesThrowWithThePath) {
  try {
    LogReader reader("/nonexistent/p3dx.log");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/p3dx.log"), std::string::npos);
  }
  EXPECT_THROW(LogWriter("/nonexistent/dir/p3dx.log"), std::runtime_error);
}

TEST(LogFile, LogPublisherStampsWithItsClock) {
  const std::string path = tempPath("publisher");
  {
    std::int64_t now = 1000;
    LogPublisher publisher(path, LogStamp::kClock, [&now] { return now += 10; });
    p3dx::state_t state{};
    state.utime = 3;
    EXPECT_TRUE(publisher.publishMessage("P3DX_STATE", state));
    EXPECT_TRUE(publisher.publishMessage("P3DX_STATE", state));
    EXPECT_TRUE(publisher.flush());
  }
  LogReader reader(path);
  LogEvent e;
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(e.timestamp_us, 1010);
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(e.timestamp_us, 1020);
  EXPECT_EQ(e.event_number, 1);
  EXPECT_EQ(reader.next(e), LogStatus::kEnd);
  std::remove(path.c_str());
}

TEST(LogFile, LogPublisherCanStampWithTheMessageUtime) {
  const std::string path = tempPath("publisher_utime");
  {
    LogPublisher publisher(path, LogStamp::kMessageUtime, [] { return std::int64_t{-7}; });
    p3dx::sonar_t sonar{};
    sonar.utime = 123456789;
    EXPECT_TRUE(publisher.publishMessage("P3DX_SONAR", sonar));
    const std::uint8_t foreign[20] = {9};
    EXPECT_TRUE(publisher.publish("OTHER", foreign, sizeof(foreign)));
  }
  LogReader reader(path);
  LogEvent e;
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(e.timestamp_us, 123456789);
  EXPECT_EQ(messageUtime(e.data.data(), e.data.size(), 0), 123456789);
  ASSERT_EQ(reader.next(e), LogStatus::kOk);
  EXPECT_EQ(e.timestamp_us, -7);  // not a p3dx type: the clock
  EXPECT_EQ(messageUtime(e.data.data(), e.data.size(), 5), 5);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace p3dx::telemetry
