#include "p3dx/arcos/emu_endpoint.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cmath>
#include <stdexcept>

#include "p3dx/arcos/fd_io.hpp"

namespace p3dx::arcos {

EmuEndpoint::~EmuEndpoint() {
  close();
}

std::string EmuEndpoint::openPty() {
  std::string path, error;
  master_fd_ = openPtyMaster(path, error);
  if (master_fd_ < 0) throw std::runtime_error("p3dx-emu: " + error);
  // Keep a slave fd open: the master then never sees EIO between clients, and the slave's
  // line discipline is raw (no echo) before any client opens it.
  slave_keep_fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave_keep_fd_ < 0 || !configureRawTerminal(slave_keep_fd_, 9600)) {
    throw std::runtime_error("p3dx-emu: cannot configure " + path);
  }
  return path;
}

int EmuEndpoint::listenTcp(int port) {
  std::string error;
  int bound = 0;
  listen_fd_ = listenLoopback(port, bound, error);
  if (listen_fd_ < 0) throw std::runtime_error("p3dx-emu: " + error);
  return bound;
}

void EmuEndpoint::wait(double timeout_s) const {
  const int fd = hasPeer() ? peerFd() : listen_fd_;
  pollfd p{fd, POLLIN, 0};
  ::poll(&p, 1, static_cast<int>(timeout_s * 1000.0));
}

bool EmuEndpoint::acceptPending() {
  if (listen_fd_ < 0 || client_fd_ >= 0) return false;
  client_fd_ = acceptClient(listen_fd_);
  return client_fd_ >= 0;
}

bool EmuEndpoint::readAvailable(std::vector<std::uint8_t>& out) {
  const int fd = peerFd();
  if (fd < 0) return true;
  std::uint8_t buf[512];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n > 0) {
      out.insert(out.end(), buf, buf + n);
      continue;
    }
    if (n == 0 && client_fd_ >= 0) {  // TCP client went away
      closeFd(client_fd_);
      return false;
    }
    return true;  // EAGAIN, EIO (pty without client) or closed
  }
}

bool EmuEndpoint::write(const std::vector<std::uint8_t>& bytes) {
  const int fd = peerFd();
  return fd >= 0 && writeAll(fd, bytes.data(), bytes.size(), 0.01);
}

bool EmuEndpoint::dropClient() {
  if (client_fd_ < 0) return false;
  closeFd(client_fd_);
  return true;
}

void EmuEndpoint::close() {
  for (int* fd : {&client_fd_, &listen_fd_, &slave_keep_fd_, &master_fd_}) closeFd(*fd);
}

}  // namespace p3dx::arcos
