#include "p3dx/arcos/transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "p3dx/arcos/crash_stop.hpp"

namespace p3dx::arcos {
namespace {

speed_t speedFor(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    default:
      return B0;
  }
}

int msFor(double timeout_s) {
  if (timeout_s <= 0.0) return 0;
  return static_cast<int>(std::ceil(timeout_s * 1000.0));
}

}  // namespace

bool configureRawTerminal(int fd, int baud) {
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) return false;
  cfmakeraw(&tio);  // no echo, no canonical mode, 8 bits, no parity
  tio.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  const speed_t speed = speedFor(baud);
  if (speed != B0) {
    cfsetispeed(&tio, speed);
    cfsetospeed(&tio, speed);
  }
  return tcsetattr(fd, TCSANOW, &tio) == 0;
}

long readWithTimeout(int fd, std::uint8_t* buffer, std::size_t n, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, msFor(timeout_s));
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (r == 0) return 0;
  if (p.revents & POLLIN) {
    const ssize_t got = ::read(fd, buffer, n);
    if (got > 0) return got;
    if (got == 0) return -1;  // EOF (peer closed)
    return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
  }
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) return -1;
  return 0;
}

bool writeAll(int fd, const std::uint8_t* bytes, std::size_t n, double timeout_s) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::send(fd, bytes + done, n - done, MSG_NOSIGNAL);
    ssize_t wr = w;
    if (w < 0 && errno == ENOTSOCK) wr = ::write(fd, bytes + done, n - done);
    if (wr > 0) {
      done += static_cast<std::size_t>(wr);
      continue;
    }
    if (wr < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, msFor(timeout_s)) <= 0) return false;
      continue;
    }
    return false;
  }
  return true;
}

SerialTransport::SerialTransport(std::string device, int baud)
    : device_(std::move(device)), baud_(baud) {}

SerialTransport::~SerialTransport() {
  close();
}

bool SerialTransport::open(std::string& error) {
  close();
  fd_ = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    error = "cannot open serial port '" + device_ + "': " + std::strerror(errno);
    return false;
  }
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
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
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
  if (speedFor(baud) == B0) return false;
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
  int one = 1;
  setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) | O_NONBLOCK);
  crash_stop_ = std::make_unique<CrashStop>(fd_);
  return true;
}

void TcpTransport::close() {
  crash_stop_.reset();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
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
