#pragma once
// A minimal HTTP / WebSocket client over a raw socket (RFC 6455 framing), so that the server's
// tests can send what a browser would, and what a browser never would.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

namespace p3dx::view::test {

inline int connectLoopback(std::uint16_t port, int recv_timeout_ms = 5000) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
    ::close(fd);
    throw std::runtime_error("connect");
  }
  timeval tv{recv_timeout_ms / 1000, (recv_timeout_ms % 1000) * 1000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  return fd;
}

inline void sendAll(int fd, const std::string& data) {
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::send(fd, data.data() + off, data.size() - off, MSG_NOSIGNAL);
    if (n <= 0) return;  // the server closed: what it answered is still readable
    off += static_cast<std::size_t>(n);
  }
}

// Sends @p request as is and returns everything the server answers until it closes.
inline std::string httpExchange(std::uint16_t port, const std::string& request) {
  const int fd = connectLoopback(port);
  sendAll(fd, request);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = ::recv(fd, buf, sizeof(buf), 0)) > 0) out.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return out;
}

// The status code of an HTTP response, 0 when there is none.
inline int statusCode(const std::string& response) {
  if (response.compare(0, 9, "HTTP/1.1 ") != 0 || response.size() < 12) return 0;
  return std::stoi(response.substr(9, 3));
}

inline std::string get(const std::string& target, const std::string& extra_headers = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra_headers + "\r\n";
}

class WsClient {
 public:
  // Connects and upgrades; status() is the HTTP status of the answer (101 when upgraded).
  WsClient(std::uint16_t port, const std::string& target = "/ws", int recv_timeout_ms = 5000)
      : fd_(connectLoopback(port, recv_timeout_ms)) {
    sendAll(fd_, get(target,
                     "Upgrade: websocket\r\nConnection: Upgrade\r\n"
                     "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                     "Sec-WebSocket-Version: 13\r\n"));
    std::string head;
    char c;
    while (head.find("\r\n\r\n") == std::string::npos && ::recv(fd_, &c, 1, 0) == 1) head += c;
    status_ = statusCode(head);
  }
  ~WsClient() { ::close(fd_); }
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  int status() const { return status_; }
  int fd() const { return fd_; }

  // The next text message (continuations joined, pings answered); nothing on close, error or
  // timeout. closeCode() then holds the close frame's code, if one came.
  std::optional<std::string> readText() {
    std::string message;
    for (;;) {
      unsigned char h[2];
      if (!readExact(h, 2)) return std::nullopt;
      const int opcode = h[0] & 0x0f;
      const bool fin = (h[0] & 0x80) != 0;
      std::uint64_t len = h[1] & 0x7f;
      if (len == 126) {
        unsigned char e[2];
        if (!readExact(e, 2)) return std::nullopt;
        len = (std::uint64_t{e[0]} << 8) | e[1];
      } else if (len == 127) {
        unsigned char e[8];
        if (!readExact(e, 8)) return std::nullopt;
        len = 0;
        for (unsigned char b : e) len = (len << 8) | b;
      }
      std::string payload(len, '\0');
      if (len > 0 && !readExact(payload.data(), len)) return std::nullopt;
      if (opcode == 0x8) {
        if (payload.size() >= 2) {
          close_code_ = (static_cast<unsigned char>(payload[0]) << 8) |
                        static_cast<unsigned char>(payload[1]);
        }
        return std::nullopt;
      }
      if (opcode == 0x9) {
        sendFrame(0xA, payload);
        continue;
      }
      message += payload;
      if (fin && (opcode == 0x1 || opcode == 0x0)) return message;
    }
  }

  void sendText(const std::string& text) { sendFrame(0x1, text); }
  int closeCode() const { return close_code_; }

 private:
  bool readExact(void* out, std::size_t n) {
    auto* p = static_cast<char*>(out);
    std::size_t got = 0;
    while (got < n) {
      const ssize_t r = ::recv(fd_, p + got, n - got, 0);
      if (r <= 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return true;
  }
  void sendFrame(int opcode, const std::string& payload) {
    std::string f;
    f += static_cast<char>(0x80 | opcode);
    const std::size_t n = payload.size();
    if (n < 126) {
      f += static_cast<char>(0x80 | n);
    } else if (n < 65536) {
      f += static_cast<char>(0x80 | 126);
      f += static_cast<char>(n >> 8);
      f += static_cast<char>(n & 0xff);
    } else {
      f += static_cast<char>(0x80 | 127);
      for (int i = 7; i >= 0; --i) f += static_cast<char>((n >> (8 * i)) & 0xff);
    }
    const unsigned char mask[4] = {0x12, 0x34, 0x56, 0x78};  // clients must mask (RFC 6455 5.3)
    for (unsigned char m : mask) f += static_cast<char>(m);
    for (std::size_t i = 0; i < n; ++i) f += static_cast<char>(payload[i] ^ mask[i % 4]);
    sendAll(fd_, f);
  }

  int fd_;
  int status_ = 0;
  int close_code_ = 0;
};

}  // namespace p3dx::view::test
