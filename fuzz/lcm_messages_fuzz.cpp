// libFuzzer target: every LCM message decoder the daemon and the tools use, through
// telemetry::decode<T> (p3dxd's command listener, p3report) and telemetry::decodeFields (p3spy,
// p3cmd). The first byte picks a type whose fingerprint is put in front of the rest, so the
// fuzzer reaches the fields at once; 255 feeds the bytes unchanged to every decoder.
// Properties: no exception escapes, no crash / UB / leak, and a message that decodes encodes
// back to exactly the bytes it was decoded from.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "p3dx/telemetry/message_json.hpp"
#include "p3dx/telemetry/messages.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

void putFingerprint(std::int64_t hash, std::vector<std::uint8_t>& out) {
  for (int i = 7; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(hash >> (8 * i)));
}

template <class Msg>
void roundTrip(const std::vector<std::uint8_t>& bytes) {
  Msg msg;
  if (!p3dx::telemetry::decode(bytes.data(), bytes.size(), msg)) return;
  const int used = msg.getEncodedSize();
  check(used > 0 && static_cast<std::size_t>(used) <= bytes.size());
  std::vector<std::uint8_t> again;
  check(p3dx::telemetry::encode(msg, again));
  check(std::memcmp(again.data(), bytes.data(), again.size()) == 0);
}

void decodeAll(const std::vector<std::uint8_t>& bytes) {
  roundTrip<p3dx::state_t>(bytes);
  roundTrip<p3dx::sonar_t>(bytes);
  roundTrip<p3dx::plan_t>(bytes);
  roundTrip<p3dx::status_t>(bytes);
  roundTrip<p3dx::command_t>(bytes);
  roundTrip<p3dx::avoidance_t>(bytes);
  roundTrip<p3dx::sim_truth_t>(bytes);
  roundTrip<p3dx::particles_t>(bytes);
  p3dx::telemetry::DecodedMessage fields;
  if (p3dx::telemetry::decodeFields(bytes.data(), bytes.size(), fields)) {
    check(!fields.type.empty());
    p3dx::telemetry::fieldsToJson(fields.fields);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::uint8_t> bytes;
  bytes.reserve(size + 8);
  switch (data[0] % 9) {
    case 0:
      putFingerprint(p3dx::state_t::getHash(), bytes);
      break;
    case 1:
      putFingerprint(p3dx::sonar_t::getHash(), bytes);
      break;
    case 2:
      putFingerprint(p3dx::plan_t::getHash(), bytes);
      break;
    case 3:
      putFingerprint(p3dx::status_t::getHash(), bytes);
      break;
    case 4:
      putFingerprint(p3dx::command_t::getHash(), bytes);
      break;
    case 5:
      putFingerprint(p3dx::avoidance_t::getHash(), bytes);
      break;
    case 6:
      putFingerprint(p3dx::sim_truth_t::getHash(), bytes);
      break;
    case 7:
      putFingerprint(p3dx::particles_t::getHash(), bytes);
      break;
    default:
      break;  // the bytes as they came
  }
  bytes.insert(bytes.end(), data + 1, data + size);
  decodeAll(bytes);
  return 0;
}
