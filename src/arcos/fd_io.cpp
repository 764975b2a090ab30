#include "p3dx/arcos/fd_io.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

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

bool setNonBlocking(int fd) {
  const int flags = fcntl(fd, F_GETFL);
  return flags >= 0 && fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

bool setTcpNoDelay(int fd) {
  int one = 1;
  return setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one)) == 0;
}

void closeFd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

int openPtyMaster(std::string& slave_path, std::string& error) {
  int fd = posix_openpt(O_RDWR | O_NOCTTY);
  if (fd < 0 || grantpt(fd) != 0 || unlockpt(fd) != 0) {
    error = std::string("cannot create a pseudo-terminal: ") + std::strerror(errno);
    closeFd(fd);
    return -1;
  }
  const char* name = ptsname(fd);
  if (!name) {
    error = "ptsname failed";
    closeFd(fd);
    return -1;
  }
  slave_path = name;
  configureRawTerminal(fd, 9600);
  setNonBlocking(fd);
  return fd;
}

int listenLoopback(int port, int& bound_port, std::string& error) {
  int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("socket failed: ") + std::strerror(errno);
    return -1;
  }
  int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(fd, 1) != 0) {
    error = "cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno);
    closeFd(fd);
    return -1;
  }
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  bound_port = ntohs(addr.sin_port);
  setNonBlocking(fd);
  return fd;
}

int acceptClient(int listen_fd) {
  const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (fd >= 0) setTcpNoDelay(fd);
  return fd;
}

}  // namespace p3dx::arcos
