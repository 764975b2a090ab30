#include "p3dx/arcos/transport.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "p3dx/arcos/commands.hpp"
#include "p3dx/arcos/crash_stop.hpp"
#include "p3dx/arcos/fd_io.hpp"

namespace p3dx::arcos {
namespace {

bool isArcosBaud(int baud) {
  return hostBaudCode(baud) >= 0;
}

std::string inUse(const std::string& device) {
  return "serial port '" + device +
         "' is in use by another program (another p3dxd?); one client per robot";
}

}  // namespace

SerialTransport::SerialTransport(std::string device, int baud)
    : device_(std::move(device)), baud_(baud) {}

SerialTransport::~SerialTransport() {
  close();
}

bool SerialTransport::open(std::string& error) {
  close();
  fd_ = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    error = errno == EBUSY ? inUse(device_)
                           : "cannot open serial port '" + device_ + "': " + std::strerror(errno);
    return false;
  }
  // One client per port: a second one would SYNC over the first one's session and knock it
  // off its link. The advisory lock refuses it at once (also for root, whom TIOCEXCL lets
  // through); TIOCEXCL makes other programs' open() fail with EBUSY.
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    error = errno == EWOULDBLOCK
                ? inUse(device_)
                : "cannot lock serial port '" + device_ + "': " + std::strerror(errno);
    closeFd(fd_);
    return false;
  }
  ioctl(fd_, TIOCEXCL);
  if (!configureRawTerminal(fd_, baud_)) {
    error = "cannot configure serial port '" + device_ + "' (raw 8N1 @ " + std::to_string(baud_) +
            "): " + std::strerror(errno);
    close();
    return false;
  }
  tcflush(fd_, TCIOFLUSH);
  crash_stop_ = std::make_unique<CrashStop>(fd_);
  return true;
}

void SerialTransport::close() {
  crash_stop_.reset();
  if (fd_ >= 0) ioctl(fd_, TIOCNXCL);  // a terminal kept open elsewhere would stay exclusive
  closeFd(fd_);
}

long SerialTransport::read(std::uint8_t* buffer, std::size_t n, double timeout_s) {
  if (fd_ < 0) return -1;
  const long r = readWithTimeout(fd_, buffer, n, timeout_s);
  if (r < 0) close();
  return r;
}

bool SerialTransport::write(const std::uint8_t* bytes, std::size_t n) {
  if (fd_ < 0) return false;
  return writeAll(fd_, bytes, n, 0.5);
}

bool SerialTransport::setBaud(int baud) {
  if (!isArcosBaud(baud)) return false;
  baud_ = baud;
  if (fd_ < 0) return true;
  tcdrain(fd_);
  return configureRawTerminal(fd_, baud);
}

std::string SerialTransport::describe() const {
  return "serial:" + device_ + "@" + std::to_string(baud_);
}

TcpTransport::TcpTransport(std::string host, int port) : host_(std::move(host)), port_(port) {}

TcpTransport::~TcpTransport() {
  close();
}

bool TcpTransport::open(std::string& error) {
  close();
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(port_);
  if (const int rc = getaddrinfo(host_.c_str(), port.c_str(), &hints, &res); rc != 0) {
    error = "cannot resolve '" + host_ + "': " + gai_strerror(rc);
    return false;
  }
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || ::connect(fd_, res->ai_addr, res->ai_addrlen) != 0) {
    error = "cannot connect to " + host_ + ":" + port + ": " + std::strerror(errno);
    freeaddrinfo(res);
    close();
    return false;
  }
  freeaddrinfo(res);
  setTcpNoDelay(fd_);
  setNonBlocking(fd_);
  crash_stop_ = std::make_unique<CrashStop>(fd_);
  return true;
}

void TcpTransport::close() {
  crash_stop_.reset();
  closeFd(fd_);
}

long TcpTransport::read(std::uint8_t* buffer, std::size_t n, double timeout_s) {
  if (fd_ < 0) return -1;
  const long r = readWithTimeout(fd_, buffer, n, timeout_s);
  if (r < 0) close();
  return r;
}

bool TcpTransport::write(const std::uint8_t* bytes, std::size_t n) {
  if (fd_ < 0) return false;
  if (!writeAll(fd_, bytes, n, 0.5)) {
    close();
    return false;
  }
  return true;
}

std::string TcpTransport::describe() const {
  return "tcp:" + host_ + ":" + std::to_string(port_);
}

}  // namespace p3dx::arcos
