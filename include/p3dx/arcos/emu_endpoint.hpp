#pragma once
/// @file
/// The robot side of the emulator's link: a pseudo-terminal, or one TCP client at a time on
/// 127.0.0.1 (like MobileSim). Opened before the emulator thread starts, then owned by it.
/// Not thread-safe.

#include <cstdint>
#include <string>
#include <vector>

namespace p3dx::arcos {

class EmuEndpoint {
 public:
  EmuEndpoint() = default;
  ~EmuEndpoint();
  EmuEndpoint(const EmuEndpoint&) = delete;
  EmuEndpoint& operator=(const EmuEndpoint&) = delete;

  /// Creates a raw pseudo-terminal; returns the slave path for the client (e.g. /dev/pts/5).
  /// @throws std::runtime_error.
  std::string openPty();
  /// Listens on 127.0.0.1:port (0 = any free port); returns the port. @throws std::runtime_error.
  int listenTcp(int port);
  /// True after openPty() or listenTcp().
  bool isOpen() const { return master_fd_ >= 0 || listen_fd_ >= 0; }
  /// True when a peer can be talking: a pty always, TCP while a client is connected.
  bool hasPeer() const { return master_fd_ >= 0 || client_fd_ >= 0; }

  /// Waits up to timeout_s for input, or for a client to connect.
  void wait(double timeout_s) const;
  /// TCP without a client: accepts one if waiting. True when a new client connected.
  bool acceptPending();
  /// Appends what the peer sent; false when the TCP client went away (it is then closed).
  bool readAvailable(std::vector<std::uint8_t>& out);
  /// Writes all bytes (10 ms at most); false when there is no peer or it fails.
  bool write(const std::vector<std::uint8_t>& bytes);
  /// TCP: closes the client connection (no-op on a pty). True when one was closed.
  bool dropClient();
  /// Closes everything (idempotent).
  void close();

 private:
  int peerFd() const { return master_fd_ >= 0 ? master_fd_ : client_fd_; }

  int master_fd_ = -1, slave_keep_fd_ = -1;  // pty
  int listen_fd_ = -1, client_fd_ = -1;      // TCP
};

}  // namespace p3dx::arcos
