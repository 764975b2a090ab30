#pragma once
/// @file
/// A run as p3report plots it: the messages of an LCM log (lcm-logger or p3dxd --record), by
/// type, with the time origin of the figures.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "p3dx/avoidance_t.hpp"
#include "p3dx/plan_t.hpp"
#include "p3dx/sonar_t.hpp"
#include "p3dx/state_t.hpp"
#include "p3dx/status_t.hpp"

namespace p3dx::report {

/// Everything p3report plots.
struct RunRecord {
  std::vector<p3dx::state_t> states;
  std::vector<p3dx::sonar_t> sonars;
  std::vector<p3dx::status_t> statuses;
  std::vector<p3dx::avoidance_t> avoidances;  ///< the avoidance step's (docs/safety.md)
  p3dx::plan_t plan{};                        ///< the last plan of the log
  bool has_plan = false;
  std::int64_t t0_us = 0;       ///< time origin of the figures (set by readRunLog)
  std::size_t foreign = 0;      ///< messages of other types
  std::size_t undecodable = 0;  ///< messages of our types that did not decode (skipped)
  /// The first few of them, "event 41 on P3DX_PLAN is not a valid plan_t" (channel printable).
  std::vector<std::string> malformed;
};

/// Reads the log at @p path into @p run; t0_us is the first state or sonar stamp (when there
/// are states). Returns true
/// when the whole log was read; false with the reader's message in @p error when it is damaged
/// (truncated or corrupt), with what was read before the damage kept in @p run. With @p robot
/// set, only that robot's channels (NAME_STATE, ...) are read; the others count as foreign.
bool readRunLog(const std::string& path, RunRecord& run, std::string& error,
                const std::string& robot = "");

/// Seconds of @p utime (us) after @p t0_us.
inline double secondsSince(std::int64_t utime, std::int64_t t0_us) {
  return static_cast<double>(utime - t0_us) * 1e-6;
}

}  // namespace p3dx::report
