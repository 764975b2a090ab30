#include "p3dx/daemon/run_summary.hpp"

#include <cstdio>
#include <sstream>

namespace p3dx::daemon {

const char* outcomeName(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kGoalReached:
      return "goal_reached";
    case RunOutcome::kGoalReachedWithCollisions:
      return "goal_reached_with_collisions";
    case RunOutcome::kBlocked:
      return "blocked";
    case RunOutcome::kStopped:
      return "stopped";
    case RunOutcome::kNoProgress:
      return "no_progress";
    case RunOutcome::kFault:
      return "fault";
  }
  return "fault";
}

bool isSuccess(RunOutcome outcome) {
  return outcome == RunOutcome::kGoalReached || outcome == RunOutcome::kStopped;
}

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

std::string toJson(const RunSummary& s) {
  std::ostringstream o;
  o << "{\n"
    << "  \"outcome\": " << quoted(outcomeName(s.outcome)) << ",\n"
    << "  \"fault\": " << quoted(s.fault) << ",\n"
    << "  \"goal_reached\": " << (s.goal_reached ? "true" : "false") << ",\n"
    << "  \"final_error_m\": " << num(s.final_error_m) << ",\n"
    << "  \"final_pose_error_m\": " << num(s.final_pose_error_m) << ",\n"
    << "  \"odometry_drift_m\": " << num(s.odometry_drift_m) << ",\n"
    << "  \"estimate_rms_m\": " << num(s.estimate_rms_m) << ",\n"
    << "  \"estimate_max_m\": " << num(s.estimate_max_m) << ",\n"
    << "  \"rms_cross_track_m\": " << num(s.rms_cross_track_m) << ",\n"
    << "  \"max_cross_track_m\": " << num(s.max_cross_track_m) << ",\n"
    << "  \"collisions\": " << s.collisions << ",\n"
    << "  \"collisions_moving\": " << s.collisions_moving << ",\n"
    << "  \"replans\": " << s.replans << ",\n"
    << "  \"detours\": " << s.detours << ",\n"
    << "  \"give_ways\": " << s.give_ways << ",\n"
    << "  \"wait_s\": " << num(s.wait_s) << ",\n"
    << "  \"bumps\": " << s.bumps << ",\n"
    << "  \"min_clearance_m\": " << num(s.min_clearance_m) << ",\n"
    << "  \"duration_s\": " << num(s.duration_s) << ",\n"
    << "  \"distance_m\": " << num(s.distance_m) << ",\n"
    << "  \"progress\": " << num(s.progress) << ",\n"
    << "  \"cycles\": " << s.loop.cycles << ",\n"
    << "  \"localization\": " << quoted(s.localization) << ",\n"
    << "  \"confidence\": " << quoted(s.confidence) << ",\n"
    << "  \"uncertain_s\": " << num(s.uncertain_s) << ",\n"
    << "  \"lost_s\": " << num(s.lost_s) << ",\n"
    << "  \"not_localized_m\": " << num(s.not_localized_m) << ",\n"
    << "  \"min_likelihood_ratio\": " << num(s.min_likelihood_ratio) << ",\n"
    << "  \"recovery_particles\": " << s.recovery_particles << ",\n"
    << "  \"localization_resets\": " << s.localization_resets << ",\n"
    << "  \"relocalization_sweeps\": " << s.relocalization_sweeps << ",\n"
    << "  \"path_checks\": " << s.path_checks << ",\n"
    << "  \"path_relocalizations\": " << s.path_relocalizations << ",\n"
    << "  \"max_path_margin\": " << num(s.max_path_margin) << ",\n"
    << "  \"path_check_waits\": " << s.path_check_waits << ",\n"
    << "  \"path_check_max_wait_s\": " << num(s.path_check_max_wait_s) << ",\n"
    << "  \"driver\": " << quoted(s.driver) << ",\n"
    << "  \"sonar_sequence\": " << quoted(s.sonar_sequence) << ",\n"
    << "  \"telemetry_dropped\": " << s.telemetry_dropped << ",\n"
    << "  \"missions\": " << s.missions << ",\n"
    << "  \"missions_succeeded\": " << s.missions_succeeded << ",\n"
    << "  \"commands_accepted\": " << s.commands_accepted << ",\n"
    << "  \"commands_rejected\": " << s.commands_rejected << ",\n"
    << "  \"commands_malformed\": " << s.commands_malformed << ",\n"
    << "  \"link_checksum_errors\": " << s.link_checksum_errors << ",\n"
    << "  \"link_resyncs\": " << s.link_resyncs << ",\n"
    << "  \"link_bytes_skipped\": " << s.link_bytes_skipped << ",\n"
    << "  \"link_losses\": " << s.link_losses << ",\n"
    << "  \"sonar_level1_cycles\": " << s.sonar_level1_cycles << ",\n"
    << "  \"sonar_level2_cycles\": " << s.sonar_level2_cycles << ",\n"
    << "  \"realtime_scheduling\": " << (s.realtime_scheduling ? "true" : "false") << ",\n"
    << "  \"timer_slack_ns\": " << s.timer_slack_ns << ",\n"
    << "  \"wake_spin_us\": " << s.wake_spin_us << ",\n"
    << "  \"memory_locked\": " << (s.memory_locked ? "true" : "false") << ",\n"
    << "  \"cpu\": " << s.cpu << ",\n"
    << "  \"loop\": {\n"
    << "    \"period_s\": " << num(s.loop.period_s) << ",\n"
    << "    \"period_mean_s\": " << num(s.loop.period_mean_s) << ",\n"
    << "    \"lateness_p50_s\": " << num(s.loop.lateness_p50_s) << ",\n"
    << "    \"lateness_p99_s\": " << num(s.loop.lateness_p99_s) << ",\n"
    << "    \"lateness_max_s\": " << num(s.loop.lateness_max_s) << ",\n"
    << "    \"compute_p50_s\": " << num(s.loop.compute_p50_s) << ",\n"
    << "    \"compute_p99_s\": " << num(s.loop.compute_p99_s) << ",\n"
    << "    \"compute_max_s\": " << num(s.loop.compute_max_s) << ",\n"
    << "    \"overruns\": " << s.loop.overruns << "\n"
    << "  }\n"
    << "}\n";
  return o.str();
}

std::string toHuman(const RunSummary& s) {
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "p3dxd: %s%s%s (%s, %s)\n"
      "  final error %.3f m, odometry drift %.3f m, estimate rms %.3f / max %.3f m\n"
      "  cross-track rms %.3f / max %.3f m, collisions %llu (moving %llu), min clearance "
      "%.3f m\n"
      "  replans %llu, detours %llu, waited %.1f s, bumps %llu\n"
      "  localization %s at the end, uncertain %.1f s, lost %.1f s (%.1f m driven), "
      "recovery particles %llu\n"
      "  %.1f s, %.1f m, %llu cycles; lateness p50 %.1f us p99 %.1f us max %.1f us, "
      "compute p99 %.1f us, overruns %llu\n"
      "  loop thread: SCHED_FIFO %s, timer slack %ld ns, wake spin %d us, memory locked %s, cpu "
      "%d\n",
      outcomeName(s.outcome), s.fault.empty() ? "" : ": ", s.fault.c_str(), s.driver.c_str(),
      s.localization.c_str(), s.final_error_m, s.odometry_drift_m, s.estimate_rms_m,
      s.estimate_max_m, s.rms_cross_track_m, s.max_cross_track_m,
      static_cast<unsigned long long>(s.collisions),
      static_cast<unsigned long long>(s.collisions_moving), s.min_clearance_m,
      static_cast<unsigned long long>(s.replans), static_cast<unsigned long long>(s.detours),
      s.wait_s, static_cast<unsigned long long>(s.bumps), s.confidence.c_str(), s.uncertain_s,
      s.lost_s, s.not_localized_m, static_cast<unsigned long long>(s.recovery_particles),
      s.duration_s, s.distance_m, static_cast<unsigned long long>(s.loop.cycles),
      s.loop.lateness_p50_s * 1e6, s.loop.lateness_p99_s * 1e6, s.loop.lateness_max_s * 1e6,
      s.loop.compute_p99_s * 1e6, static_cast<unsigned long long>(s.loop.overruns),
      s.realtime_scheduling ? "yes" : "no", s.timer_slack_ns, s.wake_spin_us,
      s.memory_locked ? "yes" : "no", s.cpu);
  std::string text = buf;
  if (s.path_checks > 0) {
    std::snprintf(buf, sizeof buf,
                  "  path checks %llu, relocalized %llu, max margin %.1f; waited for %llu, "
                  "longest %.1f ms\n",
                  static_cast<unsigned long long>(s.path_checks),
                  static_cast<unsigned long long>(s.path_relocalizations), s.max_path_margin,
                  static_cast<unsigned long long>(s.path_check_waits),
                  s.path_check_max_wait_s * 1e3);
    text += buf;
  }
  // The link's and the listener's counters, when there is a link or something went wrong.
  if (s.driver != "sim" || s.commands_malformed > 0 || s.link_checksum_errors > 0) {
    std::snprintf(buf, sizeof buf,
                  "  link: %llu checksum errors, %llu resyncs (%llu bytes skipped), %llu losses; "
                  "%llu malformed commands\n",
                  static_cast<unsigned long long>(s.link_checksum_errors),
                  static_cast<unsigned long long>(s.link_resyncs),
                  static_cast<unsigned long long>(s.link_bytes_skipped),
                  static_cast<unsigned long long>(s.link_losses),
                  static_cast<unsigned long long>(s.commands_malformed));
    text += buf;
  }
  return text;
}

}  // namespace p3dx::daemon
