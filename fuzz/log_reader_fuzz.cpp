// libFuzzer target: the LCM log file reader (p3spy --log, p3report) on arbitrary file content,
// and the message decoders on every event it returns. Properties: no exception escapes
// next(), no crash / UB / leak, events come in order until one kEnd / kTruncated / kCorrupt,
// which then stays.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/message_json.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

// One in-memory file, rewritten for each input and opened by name like a real log.
int memoryFile() {
  static const int fd = memfd_create("p3dx_log_fuzz", 0);
  check(fd >= 0);
  return fd;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace p3dx::telemetry;
  const int fd = memoryFile();
  check(ftruncate(fd, 0) == 0);
  check(pwrite(fd, data, size, 0) == static_cast<ssize_t>(size));
  LogReader reader("/proc/self/fd/" + std::to_string(fd));
  LogEvent event;
  LogStatus status = LogStatus::kOk;
  std::int64_t offset = 0;
  while ((status = reader.next(event)) == LogStatus::kOk) {
    check(reader.offset() > offset && reader.offset() <= static_cast<std::int64_t>(size));
    offset = reader.offset();
    DecodedMessage fields;
    decodeFields(event.data.data(), event.data.size(), fields);
    p3dx::plan_t plan;
    decode(event.data, plan);
    p3dx::state_t state;
    decode(event.data, state);
    messageUtime(event.data.data(), event.data.size(), 0);
  }
  check(status != LogStatus::kOk);
  check(reader.next(event) == status);
  check((status == LogStatus::kEnd) == reader.error().empty());
  return 0;
}
