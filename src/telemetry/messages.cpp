#include "p3dx/telemetry/messages.hpp"

namespace p3dx::telemetry {

namespace {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace

const char* defaultChannel(const Message& message) noexcept {
  return std::visit(Overloaded{[](const p3dx::state_t&) { return kStateChannel; },
                               [](const p3dx::sonar_t&) { return kSonarChannel; },
                               [](const p3dx::plan_t&) { return kPlanChannel; },
                               [](const p3dx::status_t&) { return kStatusChannel; },
                               [](const p3dx::reply_t&) { return kReplyChannel; },
                               [](const p3dx::avoidance_t&) { return kAvoidanceChannel; },
                               [](const p3dx::sim_truth_t&) { return kSimTruthChannel; },
                               [](const p3dx::particles_t&) { return kParticlesChannel; }},
                    message);
}

bool encode(const Message& message, std::vector<std::uint8_t>& out) {
  return std::visit([&out](const auto& msg) { return encode(msg, out); }, message);
}

std::int64_t fingerprintOf(const void* data, std::size_t size) noexcept {
  if (size < 8) return 0;
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<std::int64_t>(v);
}

namespace {

// Big-endian int32 at byte @p at; false when it is not inside the buffer.
bool readInt32(const std::uint8_t* p, std::size_t size, std::size_t at, std::int64_t& out) {
  if (at + 4 > size) return false;
  const std::uint32_t u = (std::uint32_t{p[at]} << 24) | (std::uint32_t{p[at + 1]} << 16) |
                          (std::uint32_t{p[at + 2]} << 8) | std::uint32_t{p[at + 3]};
  out = static_cast<std::int32_t>(u);
  return true;
}

}  // namespace

bool plausibleLengths(const p3dx::plan_t& /*tag*/, const void* data, std::size_t size) noexcept {
  // Layout (lcmtypes/plan_t.lcm): fingerprint 8, utime 8, n 4, seven double[n], n_waypoints 4,
  // two double[n_waypoints]. Each count must fit in the bytes that follow it.
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::int64_t n = 0;
  if (!readInt32(p, size, 16, n) || n < 0) return false;
  const std::size_t after_samples = 20 + static_cast<std::size_t>(n) * 7 * sizeof(double);
  if (after_samples > size) return false;
  std::int64_t n_waypoints = 0;
  if (!readInt32(p, size, after_samples, n_waypoints) || n_waypoints < 0) return false;
  return after_samples + 4 + static_cast<std::size_t>(n_waypoints) * 2 * sizeof(double) <= size;
}

namespace {

// Walks an encoded LCM message field by field, checking every string and array length against
// the bytes left before lcm-gen's decoder (which allocates first) sees them.
class Cursor {
 public:
  Cursor(const void* data, std::size_t size)
      : p_(static_cast<const std::uint8_t*>(data)), size_(size) {}

  // Skips @p n bytes of fixed-size fields.
  Cursor& skip(std::size_t n) {
    if (ok_ && at_ + n <= size_) {
      at_ += n;
    } else {
      ok_ = false;
    }
    return *this;
  }
  // A string: its length (including the terminating NUL, as LCM encodes it), then the text.
  Cursor& string() {
    std::int64_t len = 0;
    if (!ok_ || !readInt32(p_, size_, at_, len) || len < 1 ||
        at_ + 4 + static_cast<std::size_t>(len) > size_) {
      ok_ = false;
      return *this;
    }
    const std::size_t begin = at_ + 4;
    const std::size_t end = begin + static_cast<std::size_t>(len);  // one past the NUL
    // LCM strings are NUL-terminated text: a NUL inside, or none at the end, is not one (and
    // would not encode back to the same bytes).
    for (std::size_t i = begin; i + 1 < end; ++i) {
      if (p_[i] == 0) ok_ = false;
    }
    if (p_[end - 1] != 0) ok_ = false;
    at_ = end;
    return *this;
  }
  // A length field of @p width bytes (4 or 2, big-endian, signed), kept for the arrays after it.
  Cursor& count(int width, std::int64_t& n) {
    n = -1;
    if (!ok_ || at_ + static_cast<std::size_t>(width) > size_) {
      ok_ = false;
      return *this;
    }
    if (width == 4) {
      readInt32(p_, size_, at_, n);
    } else {
      n = static_cast<std::int16_t>((std::uint16_t{p_[at_]} << 8) | p_[at_ + 1]);
    }
    if (n < 0) ok_ = false;
    at_ += static_cast<std::size_t>(width);
    return *this;
  }
  // @p arrays arrays of @p n elements of @p element bytes each.
  Cursor& arrays(std::int64_t n, std::size_t element, std::size_t arrays = 1) {
    if (!ok_ || n < 0) {
      ok_ = false;
      return *this;
    }
    const std::size_t left = size_ - at_;
    const std::size_t per = element * arrays;
    if (per != 0 && static_cast<std::size_t>(n) > left / per) {
      ok_ = false;
      return *this;
    }
    return skip(static_cast<std::size_t>(n) * per);
  }
  bool ok() const { return ok_; }

 private:
  const std::uint8_t* p_;
  std::size_t size_;
  std::size_t at_ = 8;  // after the fingerprint
  bool ok_ = true;
};

}  // namespace

bool plausibleLengths(const p3dx::command_t& /*tag*/, const void* data, std::size_t size) noexcept {
  // lcmtypes/command_t.lcm, field by field.
  std::int64_t n = 0, sig_len = 0;
  Cursor c(data, size);
  c.skip(8).string().skip(1).string().skip(8);          // utime, robot, command, reason, seq
  c.count(4, n).arrays(n, sizeof(double), 3);           // n, x[n], y[n], theta[n]
  c.skip(16 + 8).count(2, sig_len).arrays(sig_len, 1);  // std_xy, std_theta, key_id, signature
  return c.ok();
}

bool plausibleLengths(const p3dx::status_t& /*tag*/, const void* data, std::size_t size) noexcept {
  // lcmtypes/status_t.lcm: utime, mode, fault, last_rejection, then fixed-size fields, which
  // the decoder itself checks against the bytes left.
  return Cursor(data, size).skip(8 + 1).string().string().ok();
}

bool plausibleLengths(const p3dx::reply_t& /*tag*/, const void* data, std::size_t size) noexcept {
  // lcmtypes/reply_t.lcm: utime, robot, key_id, seq, command, result, reason.
  return Cursor(data, size).skip(8).string().skip(8 + 8 + 1 + 1).string().ok();
}

bool plausibleLengths(const p3dx::avoidance_t& /*tag*/, const void* data,
                      std::size_t size) noexcept {
  // lcmtypes/avoidance_t.lcm: utime, mode, held_s, pose (3), footprint (3), side_margin,
  // stop_distance, v_in, omega_in, zone, travel_to_contact, wait_s, replans, detours, bumps;
  // the returns, the cells (two double arrays and an int8 one), the detour.
  std::int64_t n_returns = 0, n_cells = 0, n_detour = 0;
  Cursor c(data, size);
  c.skip(8 + 1 + 8 + 3 * 8 + 3 * 8 + 8 + 8 + 8 + 8 + 1 + 8 + 8 + 4 + 4 + 4);
  c.count(4, n_returns).arrays(n_returns, sizeof(double), 2);
  c.skip(8).count(4, n_cells).arrays(n_cells, 2 * sizeof(double) + 1);
  c.skip(1).count(4, n_detour).arrays(n_detour, sizeof(double), 2);
  return c.ok();
}

bool plausibleLengths(const p3dx::sim_truth_t& /*tag*/, const void* data,
                      std::size_t size) noexcept {
  // lcmtypes/sim_truth_t.lcm: utime; the people (three double arrays), the boxes (five), the
  // discs (three).
  std::int64_t n_people = 0, n_boxes = 0, n_discs = 0;
  Cursor c(data, size);
  c.skip(8).count(4, n_people).arrays(n_people, sizeof(double), 3);
  c.count(4, n_boxes).arrays(n_boxes, sizeof(double), 5);
  c.count(4, n_discs).arrays(n_discs, sizeof(double), 3);
  return c.ok();
}

bool plausibleLengths(const p3dx::particles_t& /*tag*/, const void* data,
                      std::size_t size) noexcept {
  // lcmtypes/particles_t.lcm: utime, total; n, then four float arrays.
  std::int64_t n = 0;
  Cursor c(data, size);
  c.skip(8 + 4).count(4, n).arrays(n, sizeof(float), 4);
  return c.ok();
}

const char* modeName(std::int8_t mode) noexcept {
  switch (mode) {
    case p3dx::status_t::MODE_IDLE:
      return "idle";
    case p3dx::status_t::MODE_TRACKING:
      return "tracking";
    case p3dx::status_t::MODE_STOPPED:
      return "stopped";
    case p3dx::status_t::MODE_DONE:
      return "done";
    case p3dx::status_t::MODE_FAULT:
      return "fault";
    case p3dx::status_t::MODE_PLANNING:
      return "planning";
    case p3dx::status_t::MODE_PAUSED:
      return "paused";
    case p3dx::status_t::MODE_WAITING:
      return "waiting";
    default:
      return "unknown";
  }
}

const char* commandName(std::int8_t command) noexcept {
  switch (command) {
    case p3dx::command_t::CMD_PUBLISH_PLAN:
      return "plan";
    case p3dx::command_t::CMD_STOP:
      return "stop";
    case p3dx::command_t::CMD_GOTO:
      return "goto";
    case p3dx::command_t::CMD_MISSION:
      return "mission";
    case p3dx::command_t::CMD_CANCEL:
      return "cancel";
    case p3dx::command_t::CMD_PAUSE:
      return "pause";
    case p3dx::command_t::CMD_RESUME:
      return "resume";
    case p3dx::command_t::CMD_SET_POSE:
      return "set_pose";
    default:
      return "unknown";
  }
}

const char* replyResultName(std::int8_t result) noexcept {
  switch (result) {
    case p3dx::reply_t::ACCEPTED:
      return "accepted";
    case p3dx::reply_t::REJECTED:
      return "rejected";
    case p3dx::reply_t::DONE:
      return "done";
    case p3dx::reply_t::FAILED:
      return "failed";
    default:
      return "unknown";
  }
}

}  // namespace p3dx::telemetry
