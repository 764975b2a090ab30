#pragma once
/// @file
/// File-descriptor plumbing of the ARCOS links, one home for both ends: the client transports
/// (transport.hpp) and the emulator's robot-side endpoint (emu_endpoint.hpp). POSIX only; no
/// call blocks longer than its time-out.

#include <cstddef>
#include <cstdint>
#include <string>

namespace p3dx::arcos {

/// Puts a terminal fd in raw 8N1 mode without flow control at `baud` (docs/arcos.md, "Link");
/// false on failure. A `baud` that is not an ARCOS rate keeps the current speed.
bool configureRawTerminal(int fd, int baud);

/// Waits up to timeout_s for fd to be readable, then reads; -1 on error/EOF, 0 on time-out.
long readWithTimeout(int fd, std::uint8_t* buffer, std::size_t n, double timeout_s);
/// Writes all bytes to a (possibly non-blocking) fd, polling for up to timeout_s.
bool writeAll(int fd, const std::uint8_t* bytes, std::size_t n, double timeout_s);

/// Sets O_NONBLOCK; false on failure.
bool setNonBlocking(int fd);
/// Sets TCP_NODELAY (ARCOS packets are small and latency matters); false on failure.
bool setTcpNoDelay(int fd);
/// Closes fd when open and sets it to -1.
void closeFd(int& fd);

/// Creates a pseudo-terminal master (raw, non-blocking); returns its fd and the slave's path in
/// `slave_path`, or -1 with a message in `error`.
int openPtyMaster(std::string& slave_path, std::string& error);
/// Listens on 127.0.0.1:port (0 = any free port; non-blocking, backlog 1). Returns the fd and
/// the bound port in `bound_port`, or -1 with a message in `error`.
int listenLoopback(int port, int& bound_port, std::string& error);
/// Accepts one pending client (non-blocking, TCP_NODELAY); -1 when none is waiting.
int acceptClient(int listen_fd);

}  // namespace p3dx::arcos
