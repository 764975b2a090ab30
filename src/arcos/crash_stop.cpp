#include "p3dx/arcos/crash_stop.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <exception>
#include <mutex>
#include <vector>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/packet.hpp"

namespace p3dx::arcos {

namespace {

// The signals a crashing process dies of. SIGKILL cannot be caught; for it the firmware
// watchdog is the only stop (docs/arcos.md, "Watchdog").
constexpr std::array<int, 5> kFatalSignals = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};

struct StopBytes {
  std::array<std::uint8_t, 64> bytes{};
  std::size_t size = 0;
};

const StopBytes& stopBytesOnce() {
  static const StopBytes s = [] {
    StopBytes out;
    std::vector<std::uint8_t> all;
    for (const auto& packet : {encodeCommand(cmd::kStop), encodeCommand(cmd::kVel, 0),
                               encodeCommand(cmd::kRVel, 0), encodeCommand(cmd::kClose)}) {
      all.insert(all.end(), packet.begin(), packet.end());
    }
    for (std::size_t i = 0; i < all.size() && i < out.bytes.size(); ++i) out.bytes[i] = all[i];
    out.size = all.size() < out.bytes.size() ? all.size() : out.bytes.size();
    return out;
  }();
  return s;
}

// Process-wide by necessity (see the header): the armed descriptors, -1 when free.
std::array<std::atomic<int>, CrashStop::kMaxLinks> g_fds = {-1, -1, -1, -1};
std::array<struct sigaction, kFatalSignals.size()> g_previous{};
std::terminate_handler g_previous_terminate = nullptr;
std::once_flag g_installed;
std::atomic<bool> g_sent{false};

// std::terminate ends in abort(), whose SIGABRT comes here too: say it once.
void sendOnce() noexcept {
  if (!g_sent.exchange(true)) CrashStop::sendToAll();
}

void onFatalSignal(int sig) {
  sendOnce();
  // Hand the signal on as if we had not been here: the previous action (a sanitizer's
  // report, or the default: core dump and the usual exit status).
  for (std::size_t i = 0; i < kFatalSignals.size(); ++i) {
    if (kFatalSignals[i] == sig) sigaction(sig, &g_previous[i], nullptr);
  }
  raise(sig);
}

[[noreturn]] void onTerminate() {
  sendOnce();
  if (g_previous_terminate != nullptr) g_previous_terminate();
  std::abort();
}

void installHandlers() {
  stopBytesOnce();  // computed here, never in a handler
  struct sigaction action {};
  action.sa_handler = &onFatalSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  for (std::size_t i = 0; i < kFatalSignals.size(); ++i) {
    sigaction(kFatalSignals[i], &action, &g_previous[i]);
  }
  g_previous_terminate = std::set_terminate(&onTerminate);
}

}  // namespace

CrashStop::CrashStop(int fd) noexcept {
  if (fd < 0) return;
  try {
    std::call_once(g_installed, &installHandlers);
  } catch (...) {
    return;  // std::system_error from call_once: leave the link unarmed
  }
  for (int i = 0; i < kMaxLinks; ++i) {
    int expected = -1;
    if (g_fds[i].compare_exchange_strong(expected, fd)) {
      slot_ = i;
      return;
    }
  }
}

CrashStop::~CrashStop() {
  if (slot_ >= 0) g_fds[slot_].store(-1);
}

const std::uint8_t* CrashStop::stopBytes(std::size_t& size) noexcept {
  const StopBytes& s = stopBytesOnce();
  size = s.size;
  return s.bytes.data();
}

void CrashStop::sendToAll() noexcept {
  const StopBytes& s = stopBytesOnce();
  const int saved_errno = errno;
  for (auto& slot : g_fds) {
    const int fd = slot.load();
    if (fd < 0) continue;
    std::size_t done = 0;
    while (done < s.size) {
      const ssize_t n = ::write(fd, s.bytes.data() + done, s.size - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        break;  // the link is gone or would block: nothing more to do from here
      }
    }
  }
  errno = saved_errno;
}

}  // namespace p3dx::arcos
