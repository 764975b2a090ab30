#pragma once
/// @file
/// Last words to the robot when the process dies. A daemon that crashes (an uncaught
/// exception, SIGSEGV, SIGABRT, ...) takes its I/O thread with it; without this the P3-DX
/// keeps its last velocity until the firmware watchdog stops it about 2 s later
/// (docs/arcos.md, "Watchdog"). CrashStop writes ARCOS STOP, VEL 0, RVEL 0 and CLOSE straight
/// to the link's file descriptor from the fatal-signal handler and from std::terminate.
///
/// Why process-wide state: a signal handler can reach nothing else. The state is a fixed
/// table of armed descriptors with their precomputed bytes; the handler only calls write(2)
/// (async-signal-safe) and then re-raises the signal with its default action, so the process
/// still dies as it would have (core dump, exit status).

#include <cstddef>
#include <cstdint>

namespace p3dx::arcos {

/// An armed link: while it lives, a fatal signal or std::terminate sends the stop bytes to
/// @p fd. Construct it after the link is open and destroy it before the link is closed.
/// Up to kMaxLinks links can be armed at once; more are ignored (arm() says so).
class CrashStop {
 public:
  /// The largest number of links armed at the same time.
  static constexpr int kMaxLinks = 4;

  /// Arms @p fd (a serial port or socket in any mode). Installs the handlers on first use.
  explicit CrashStop(int fd) noexcept;
  /// Disarms.
  ~CrashStop();
  CrashStop(const CrashStop&) = delete;
  CrashStop& operator=(const CrashStop&) = delete;

  /// False when the table was full (or fd < 0) and this link is not armed.
  bool armed() const noexcept { return slot_ >= 0; }

  /// The bytes written on a crash: STOP, VEL 0, RVEL 0, CLOSE (ARCOS command packets).
  static const std::uint8_t* stopBytes(std::size_t& size) noexcept;

  /// Writes the stop bytes to every armed link now. Async-signal-safe; what the handlers call.
  static void sendToAll() noexcept;

 private:
  int slot_ = -1;
};

}  // namespace p3dx::arcos
