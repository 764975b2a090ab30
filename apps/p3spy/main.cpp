/// p3spy: a terminal inspector of LCM traffic in the style of lcm-spy.
///
///   p3spy [--url URL]                     live table; arrows / j k select, q or Ctrl-C quits
///   p3spy --log FILE [--channel CH]       the same over an LCM log, no real-time waiting
///   p3spy --follow REGEX [--log FILE]     each matching message as one JSON line on stdout
///
/// Exit status: 0 on success; 1 for a file / URL that cannot be opened; 2 for a usage error (an
/// unknown option, a bad --robot or --follow regex) or when a log is truncated or corrupt (what
/// could be read is still printed).

#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include <lcm/lcm-cpp.hpp>
#include "common/cli.hpp"

#include "p3dx/telemetry/channel_table.hpp"
#include "p3dx/telemetry/lcm_subscriber.hpp"
#include "p3dx/telemetry/log_file.hpp"
#include "p3dx/telemetry/message_json.hpp"
#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/robot_channels.hpp"
#include "p3dx/telemetry/udpm_filter.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;  // set by SIGINT / SIGTERM; the only global, for signals

void onSignal(int) {
  g_stop = 1;
}

void installSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll() returns EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::int64_t nowUs() {
  return p3dx::telemetry::wallClockUs();
}

/// The terminal in non-canonical, no-echo mode for the lifetime of the object (Ctrl-C still
/// raises SIGINT), in the alternate screen with the cursor hidden; restored on destruction.
class RawTerminal {
 public:
  RawTerminal() {
    if (tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    if (tcsetattr(STDIN_FILENO, TCSANOW, &raw) != 0) return;
    active_ = true;
    std::fputs("\x1b[?1049h\x1b[?25l", stdout);
    std::fflush(stdout);
  }
  ~RawTerminal() {
    if (!active_) return;
    std::fputs("\x1b[?25h\x1b[?1049l", stdout);
    std::fflush(stdout);
    tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

 private:
  termios saved_{};
  bool active_ = false;
};

int terminalWidth() {
  winsize ws{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 100;
}

/// Moves @p selected by @p delta through @p names (wrapping); picks the first when empty.
std::string moveSelection(const std::vector<std::string>& names, const std::string& selected,
                          int delta) {
  if (names.empty()) return selected;
  int index = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == selected) index = static_cast<int>(i) + delta;
  }
  const int n = static_cast<int>(names.size());
  return names[static_cast<std::size_t>(((index % n) + n) % n)];
}

// The robot whose channels are shown (--robot; default p3dx): its NAME_STATE is selected first.
std::string g_state_channel = p3dx::telemetry::kStateChannel;  // set once in main

std::string defaultSelection(const p3dx::telemetry::ChannelTable& table,
                             const std::string& wanted) {
  if (!wanted.empty()) return wanted;
  if (table.find(g_state_channel) != nullptr) return g_state_channel;
  const auto names = table.names();
  return names.empty() ? std::string() : names.front();
}

/// Flushes stdout; false (and a message on stderr) when a write to it failed, e.g. ENOSPC of
/// `> /dev/full` (a closed pipe ends p3spy by SIGPIPE).
bool stdoutWritten() {
  // errno still holds the failed write's error when the stream went bad on an earlier write.
  if (std::cout) {
    errno = 0;
    std::cout.flush();
  }
  if (std::cout) return true;
  const int err = errno;
  std::cerr << "p3spy: cannot write to stdout"
            << (err != 0 ? std::string(": ") + std::strerror(err) : std::string()) << '\n';
  return false;
}

/// Reads a whole log. Returns 0, or 2 after a message on stderr when the log is damaged, or 1
/// when stdout cannot be written.
int readLog(const std::string& path, const p3dx::telemetry::ChannelFilter* follow,
            const std::string& prefix, p3dx::telemetry::ChannelTable& table) {
  using namespace p3dx::telemetry;
  LogReader reader(path);  // throws when it cannot be opened
  LogEvent event;
  LogStatus status;
  while ((status = reader.next(event)) == LogStatus::kOk) {
    if (event.channel.compare(0, prefix.size(), prefix) != 0) continue;  // another robot's
    table.add(event.channel, event.timestamp_us, event.data.data(), event.data.size());
    if (follow && follow->matches(event.channel)) {
      std::cout << p3dx::telemetry::messageJsonLine(event.channel, event.timestamp_us,
                                                    event.data.data(), event.data.size())
                << '\n';
      if (!std::cout) break;
    }
  }
  if (!stdoutWritten()) return 1;
  if (status != LogStatus::kEnd) {
    std::cerr << "p3spy: " << path << ": " << reader.error() << '\n';
    return 2;
  }
  return 0;
}

/// Live subscriber state.
struct Live {
  p3dx::telemetry::ChannelTable table;
  const p3dx::telemetry::ChannelFilter* follow = nullptr;
  bool write_failed = false;  ///< stdout could not be written: the run ends with an error
  void onMessage(const std::string& channel, const void* data, std::size_t size,
                 std::int64_t recv_utime) {
    table.add(channel, recv_utime, data, size);
    if (follow && follow->matches(channel)) {
      std::cout << p3dx::telemetry::messageJsonLine(channel, recv_utime, data, size) << std::endl;
      if (!std::cout) write_failed = true;
    }
  }
};

int runLive(const std::string& url, const p3dx::telemetry::ChannelFilter* follow, double duration_s,
            const std::string& prefix, const std::string& wanted_channel) {
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "p3spy: cannot open LCM at '" << url << "'\n";
    return 1;
  }
  Live live;
  live.follow = follow;
  p3dx::telemetry::LcmSubscription subscription(
      lcm, prefix + ".*",
      [&live](const std::string& channel, const void* data, std::size_t size, std::int64_t t) {
        live.onMessage(channel, data, size, t);
      });
  // Only what is sent to the group is shown: a unicast to the port is not telemetry.
  try {
    p3dx::telemetry::restrictUdpmReceivers(url);
  } catch (const std::exception& e) {
    std::cerr << "p3spy: " << e.what() << "\n";
    return 1;
  }

  const bool interactive = !follow && isatty(STDIN_FILENO) && isatty(STDOUT_FILENO);
  std::optional<RawTerminal> terminal;
  if (interactive) terminal.emplace();
  std::string selected = wanted_channel;
  const std::int64_t start_us = nowUs();
  std::int64_t next_draw_us = 0;
  while (g_stop == 0 && !live.write_failed) {
    if (duration_s > 0 && nowUs() - start_us >= static_cast<std::int64_t>(duration_s * 1e6)) {
      break;
    }
    pollfd fds[2] = {{lcm.getFileno(), POLLIN, 0}, {STDIN_FILENO, POLLIN, 0}};
    const int n = poll(fds, interactive ? 2 : 1, 100);
    if (n < 0) continue;  // EINTR: g_stop is checked above
    if (fds[0].revents & POLLIN) lcm.handleTimeout(0);
    if (interactive && (fds[1].revents & POLLIN)) {
      char keys[16];
      const ssize_t got = read(STDIN_FILENO, keys, sizeof(keys));
      for (ssize_t i = 0; i < got; ++i) {
        const char k = keys[i];
        if (k == 'q' || k == 'Q') g_stop = 1;
        const bool up = k == 'k' || (k == 'A' && i >= 2 && keys[i - 1] == '[');
        const bool down = k == 'j' || (k == 'B' && i >= 2 && keys[i - 1] == '[');
        if (up || down) selected = moveSelection(live.table.names(), selected, up ? -1 : 1);
      }
    }
    const std::int64_t now = nowUs();
    if (interactive && now >= next_draw_us) {
      next_draw_us = now + 250000;
      if (selected.empty()) selected = defaultSelection(live.table, "");
      std::string screen = "\x1b[H\x1b[2Jp3spy  " + url + "   (j/k or arrows: select, q: quit)\n\n";
      screen += live.table.renderTable(selected, true, now) + "\n";
      screen += live.table.renderLatest(selected, terminalWidth());
      std::fputs(screen.c_str(), stdout);
      std::fflush(stdout);
    }
  }
  terminal.reset();
  if (!follow) {
    const std::string sel = defaultSelection(live.table, selected);
    std::cout << live.table.renderTable(sel, true, nowUs()) << '\n'
              << live.table.renderLatest(sel, terminalWidth());
  }
  return stdoutWritten() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"p3spy: inspect p3dx LCM traffic, live or from an LCM log"};
  std::string url = p3dx::telemetry::kDefaultLcmUrl;
  std::string log_path;
  std::string follow_regex;
  std::string channel;
  double duration_s = 0.0;
  std::string robot;
  app.add_option("--robot", robot, "only this robot's channels (robot.name: NAME_STATE, ...)");
  app.add_option("--url", url, "LCM URL to listen on (live mode)")->capture_default_str();
  app.add_option("--log", log_path, "read an LCM log (lcm-logger, p3dxd --record) instead");
  app.add_option("--follow", follow_regex,
                 "print each message of the channels matching this regex as one JSON line");
  app.add_option("--channel", channel, "channel whose latest fields are shown");
  app.add_option("--duration", duration_s, "live mode: stop after this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  p3dx::apps::addVersion(app, "p3spy");
  if (const int rc = p3dx::apps::parseCommandLine(app, "p3spy", argc, argv); rc >= 0) return rc;

  std::string prefix;  // empty: every channel
  if (!robot.empty()) {
    if (const std::string why = p3dx::telemetry::robotNameError(robot); !why.empty()) {
      std::cerr << "p3spy: --robot '" << robot << "': " << why << "\n";
      return p3dx::apps::kExitUsage;
    }
    prefix = p3dx::telemetry::robotChannel(robot, "");
    g_state_channel = p3dx::telemetry::robotChannel(robot, "STATE");
  }
  std::unique_ptr<p3dx::telemetry::ChannelFilter> filter;
  if (!follow_regex.empty()) {
    try {
      filter = std::make_unique<p3dx::telemetry::ChannelFilter>(follow_regex);
    } catch (const std::invalid_argument& e) {
      std::cerr << "p3spy: --follow: " << e.what() << '\n';
      return p3dx::apps::kExitUsage;
    }
  }
  const p3dx::telemetry::ChannelFilter* follow = filter.get();
  installSignalHandlers();
  try {
    if (log_path.empty()) return runLive(url, follow, duration_s, prefix, channel);
    p3dx::telemetry::ChannelTable table;
    const int rc = readLog(log_path, follow, prefix, table);
    if (!follow) {
      const std::string sel = defaultSelection(table, channel);
      std::cout << "p3spy  " << p3dx::telemetry::printable(log_path) << "\n\n"
                << table.renderTable(sel, false, 0) << '\n'
                << table.renderLatest(sel, 100);
      if (!stdoutWritten()) return 1;
    }
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "p3spy: " << e.what() << '\n';
    return 1;
  }
}
