#include "p3dx/report/run_record.hpp"

#include <algorithm>
#include <utility>

#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/message_json.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/robot_channels.hpp"

namespace p3dx::report {
namespace {

// A message with our fingerprint that does not decode (a bad array or string length): counted,
// described for the first few, skipped; the rest of the log is still read.
void badMessage(const telemetry::LogEvent& e, const char* type, RunRecord& run) {
  constexpr std::size_t kDescribed = 3;
  if (++run.undecodable <= kDescribed) {
    run.malformed.push_back("event " + std::to_string(e.event_number) + " on " +
                            telemetry::printable(e.channel) + " is not a valid " + type);
  }
}

template <class Msg>
bool decodeInto(const telemetry::LogEvent& e, std::vector<Msg>& out, RunRecord& run) {
  Msg msg{};
  if (!telemetry::decode(e.data, msg)) {
    badMessage(e, Msg::getTypeName(), run);
    return false;
  }
  out.push_back(std::move(msg));
  return true;
}

}  // namespace

bool readRunLog(const std::string& path, RunRecord& run, std::string& error,
                const std::string& robot) {
  using namespace p3dx::telemetry;
  const std::string prefix = robot.empty() ? std::string() : robotChannel(robot, "");
  LogReader reader(path);
  LogEvent e;
  LogStatus status;
  while ((status = reader.next(e)) == LogStatus::kOk) {
    if (e.channel.compare(0, prefix.size(), prefix) != 0) {
      ++run.foreign;  // another robot's
      continue;
    }
    const std::int64_t fp = fingerprintOf(e.data.data(), e.data.size());
    if (fp == p3dx::state_t::getHash()) {
      decodeInto(e, run.states, run);
    } else if (fp == p3dx::sonar_t::getHash()) {
      decodeInto(e, run.sonars, run);
    } else if (fp == p3dx::status_t::getHash()) {
      decodeInto(e, run.statuses, run);
    } else if (fp == p3dx::avoidance_t::getHash()) {
      decodeInto(e, run.avoidances, run);
    } else if (fp == p3dx::plan_t::getHash()) {
      p3dx::plan_t plan{};
      if (decode(e.data, plan)) {
        run.plan = std::move(plan);
        run.has_plan = true;
      } else {
        badMessage(e, p3dx::plan_t::getTypeName(), run);
      }
    } else {
      ++run.foreign;
    }
  }
  if (!run.states.empty()) {
    run.t0_us = run.states.front().utime;
    if (!run.sonars.empty()) run.t0_us = std::min(run.t0_us, run.sonars.front().utime);
  }
  if (status != LogStatus::kEnd) {
    error = reader.error();
    return false;
  }
  return true;
}

}  // namespace p3dx::report
