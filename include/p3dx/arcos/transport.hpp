#pragma once
/// @file
/// Byte links to the robot: a serial port (termios raw 8N1, no flow control) or a TCP socket
/// (MobileSim / AMRISim, or p3dx-emu). Owned by one thread (the driver's I/O thread); not
/// thread-safe. No call blocks longer than its time-out.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace p3dx::arcos {

class CrashStop;

/// A bidirectional byte stream.
class Transport {
 public:
  virtual ~Transport() = default;
  /// Opens the link; false with a message in `error` on failure. Re-opening an open link
  /// closes it first.
  virtual bool open(std::string& error) = 0;
  /// Closes the link (idempotent).
  virtual void close() = 0;
  /// True between a successful open() and close() / a fatal error.
  virtual bool isOpen() const = 0;
  /// Waits up to timeout_s for data and reads what is available (at most n bytes).
  /// Returns the byte count (0 on time-out) or -1 when the link failed (it is then closed).
  virtual long read(std::uint8_t* buffer, std::size_t n, double timeout_s) = 0;
  /// Writes all bytes, waiting at most ~0.5 s for the link to drain; false on failure.
  virtual bool write(const std::uint8_t* bytes, std::size_t n) = 0;
  /// Changes the line speed (serial only); false when unsupported or it fails.
  virtual bool setBaud(int baud) {
    (void)baud;
    return false;
  }
  /// Current line speed, 0 for a link without one (TCP).
  virtual int baud() const { return 0; }
  /// Short description for logs ("serial:/dev/ttyUSB0@9600", "tcp:127.0.0.1:8101").
  virtual std::string describe() const = 0;
};

/// A serial device (or a pseudo-terminal slave) in raw mode, 8N1, no flow control. Open, it
/// holds the port exclusively (flock + TIOCEXCL): a second client is refused at open() with
/// "in use" and never gets to send a byte.
class SerialTransport final : public Transport {
 public:
  /// `device` e.g. "/dev/ttyUSB0"; `baud` one of 9600, 19200, 38400, 57600, 115200.
  SerialTransport(std::string device, int baud);
  ~SerialTransport() override;
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;
  bool open(std::string& error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  long read(std::uint8_t* buffer, std::size_t n, double timeout_s) override;
  bool write(const std::uint8_t* bytes, std::size_t n) override;
  bool setBaud(int baud) override;
  int baud() const override { return baud_; }
  std::string describe() const override;

 private:
  std::string device_;
  int baud_;
  int fd_ = -1;
  std::unique_ptr<CrashStop> crash_stop_;  // armed while open: a crashing process stops the robot
};

/// A TCP client connection (TCP_NODELAY).
class TcpTransport final : public Transport {
 public:
  /// `host` a numeric IPv4 address or a resolvable name; `port` e.g. 8101.
  TcpTransport(std::string host, int port);
  ~TcpTransport() override;
  TcpTransport(const TcpTransport&) = delete;
  TcpTransport& operator=(const TcpTransport&) = delete;
  bool open(std::string& error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  long read(std::uint8_t* buffer, std::size_t n, double timeout_s) override;
  bool write(const std::uint8_t* bytes, std::size_t n) override;
  std::string describe() const override;

 private:
  std::string host_;
  int port_;
  int fd_ = -1;
  std::unique_ptr<CrashStop> crash_stop_;  // armed while open: a crashing process stops the robot
};

}  // namespace p3dx::arcos
