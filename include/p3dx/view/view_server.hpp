#pragma once
/// @file
/// p3view's HTTP + WebSocket server (Boost.Beast, docs/view.md): serves the page and the map,
/// upgrades `/ws` to a WebSocket, and pushes text frames to every connected page. One thread
/// runs all the I/O; broadcast() never waits for a client (each has a bounded drop-oldest queue).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace p3dx::view {

/// What the server serves and how much it accepts.
struct ViewServerOptions {
  std::string address = "127.0.0.1";  ///< IPv4 or IPv6 literal to bind
  std::uint16_t port = 8080;          ///< 0: any free port (see ViewServer::port())
  /// When not empty, every request must carry it: `?token=...` or `Authorization: Bearer ...`.
  std::string token;
  std::string index_html;                    ///< the page, served at `/` and `/index.html`
  std::string map_png;                       ///< served at `/map.png` when not empty
  std::size_t queue_capacity = 64;           ///< frames queued per client before the oldest go
  std::size_t max_clients = 16;              ///< more WebSocket clients get 503
  std::size_t max_header_bytes = 8192;       ///< a larger request head gets 431
  std::size_t max_body_bytes = 4096;         ///< a larger request body gets 413
  std::size_t max_ws_message_bytes = 16384;  ///< a larger message from a page closes it (1009)
  double idle_timeout_s = 10.0;  ///< a client that answers no ping for this long is dropped
};

/// Counters, for tests and the log.
struct ViewServerStats {
  std::size_t clients = 0;          ///< WebSocket clients connected now
  std::int64_t frames_queued = 0;   ///< frames handed to clients' queues
  std::int64_t frames_dropped = 0;  ///< frames dropped from full queues (slow clients)
  std::int64_t http_errors = 0;     ///< requests answered 4xx/5xx
};

class ViewServer {
 public:
  /// The frames a new client gets first (called on the server's thread).
  using SnapshotFn = std::function<std::vector<std::string>()>;
  /// Called on the server's thread for each text message from a page; @p commands_allowed is
  /// true when the client proved the token (or none is required). Returns frames for that
  /// client only (e.g. an error), possibly none.
  using MessageFn =
      std::function<std::vector<std::string>(const std::string& text, bool commands_allowed)>;

  /// Binds and starts the I/O thread. @throws std::runtime_error naming the address when it
  /// cannot listen.
  ViewServer(ViewServerOptions options, SnapshotFn snapshot, MessageFn on_message);
  /// stop().
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  /// The port listened on (the chosen one when options.port was 0).
  std::uint16_t port() const noexcept;

  /// Queues @p frame for every connected client. Thread-safe, never blocks on a client.
  void broadcast(const std::string& frame);

  ViewServerStats stats() const;

  /// Closes everything and joins the I/O thread. Idempotent.
  void stop();

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// True when @p address is a loopback address (127.0.0.0/8, ::1, "localhost").
bool isLoopbackAddress(const std::string& address);

/// Splits "HOST:PORT" (or "[V6]:PORT"). @throws std::invalid_argument naming the bad part.
void parseListen(const std::string& listen, std::string& host, std::uint16_t& port);

}  // namespace p3dx::view
