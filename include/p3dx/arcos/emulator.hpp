#pragma once
/// @file
/// The robot side of ARCOS, for tests and for `p3dx-emu`: a P3-DX-SH controller that behaves
/// like the real one (docs/arcos.md), not like the forgiving simulator: motors disabled until
/// ENABLE 1, a 2 s watchdog that stops the robot, acceleration limits, a latched STOP button,
/// sonar fired one disc per 40 ms with only the new readings in each SIP. Speaks over a
/// pseudo-terminal or one TCP client on 127.0.0.1. Fault injection for tests. Library target
/// p3dx::arcos_emulator (the driver library does not carry it).
///
/// The pieces: EmuController (the protocol and the motion, no I/O), EmuEndpoint (the pty or
/// TCP end of the link), FaultInjector (what the link does wrong), EmuWorld (the physics;
/// UnicycleWorld by default, SimCoreWorld for the project's simulator). Emulator runs them on
/// one thread.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "p3dx/arcos/emu_controller.hpp"
#include "p3dx/arcos/emu_endpoint.hpp"
#include "p3dx/arcos/emu_faults.hpp"
#include "p3dx/arcos/emu_params.hpp"
#include "p3dx/arcos/emu_world.hpp"
#include "p3dx/arcos/packet.hpp"

namespace p3dx::arcos {

/// The emulated controller. One thread (start/stop); all public methods are thread-safe.
class Emulator {
 public:
  /// `world` null -> UnicycleWorld at the origin.
  explicit Emulator(EmulatorParams params = {}, std::unique_ptr<EmuWorld> world = nullptr);
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  /// Creates a pseudo-terminal (raw); returns the slave path for the client (e.g. /dev/pts/5).
  /// Call before start(). @throws std::runtime_error.
  std::string openPty();
  /// Listens on 127.0.0.1:port (0 = any free port), one client at a time; returns the port.
  /// Call before start(). @throws std::runtime_error.
  int listenTcp(int port);
  /// Starts the controller thread. @throws std::logic_error without an endpoint.
  void start();
  /// Stops the thread and closes the endpoint (idempotent).
  void stop();

  /// Replaces the fault configuration (reseeds the fault generator).
  void setFaults(const FaultConfig& faults);
  /// No SIPs for duration_s (commands are still obeyed).
  void stallSips(double duration_s);
  /// Link cut for duration_s: pty: nothing passes either way, the session stays open (as a
  /// pulled cable); TCP: the client is disconnected, the session ends, no accept meanwhile.
  void dropLink(double duration_s);
  /// Sends n random bytes now (outside any packet).
  void injectGarbage(std::size_t n);
  /// Latches (true) or releases the red STOP button; latching disables the motors, which stay
  /// disabled after release until ENABLE 1.
  void setStopButton(bool latched);
  /// Forces STALL_BUMPERS bits in the SIPs (0 = from the world).
  void setStallBumpers(std::uint16_t bits);
  /// Snapshot of the state and counters.
  EmulatorStatus status() const;

 private:
  void run();
  void serviceEndpoint(double now);
  void handleReceived(double now);
  void sendPacket(const Packet& packet);
  void sendRaw(const std::vector<std::uint8_t>& bytes);
  double now() const;

  std::unique_ptr<EmuWorld> world_;
  EmuEndpoint endpoint_;
  bool tcp_ = false;
  mutable std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> running_{false};

  // Under mutex_.
  EmuController controller_;
  FaultInjector faults_;
  PacketReceiver receiver_;
  bool client_connected_ = false;
  std::size_t discarded_rx_ = 0, packets_dropped_ = 0;
  double last_step_s_ = 0.0, sip_stall_until_ = 0.0, link_down_until_ = 0.0;
  bool drop_client_ = false;  ///< dropLink() on TCP: close the client in the thread
  std::vector<std::uint8_t> rx_bytes_;
  std::vector<Packet> rx_packets_, replies_;
};

}  // namespace p3dx::arcos
