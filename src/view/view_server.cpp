#include "p3dx/view/view_server.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "p3dx/view/drop_oldest_queue.hpp"

namespace p3dx::view {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Frame = std::shared_ptr<const std::string>;

class WsSession;

// Equal-time comparison, so the token cannot be guessed a character at a time by timing.
bool sameSecret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string queryValue(const std::string& query, const std::string& key) {
  std::size_t pos = 0;
  while (pos <= query.size()) {
    const std::size_t end = std::min(query.find('&', pos), query.size());
    const std::string item = query.substr(pos, end - pos);
    if (item.compare(0, key.size() + 1, key + "=") == 0) return item.substr(key.size() + 1);
    pos = end + 1;
  }
  return {};
}

}  // namespace

class ViewServer::Impl {
 public:
  Impl(ViewServerOptions options, SnapshotFn snapshot, MessageFn on_message)
      : options_(std::move(options)),
        snapshot_(std::move(snapshot)),
        on_message_(std::move(on_message)) {}

  void start();
  void stop();
  void broadcast(const std::string& frame);
  ViewServerStats stats() const;
  std::uint16_t port() const noexcept { return port_; }

  // Used by the sessions (on the I/O thread, except the counters).
  void add(const std::shared_ptr<WsSession>& s);
  void remove(const std::shared_ptr<WsSession>& s);
  std::size_t clientCount() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return sessions_.size();
  }
  const ViewServerOptions& options() const { return options_; }
  std::vector<std::string> snapshot() {
    return snapshot_ ? snapshot_() : std::vector<std::string>{};
  }
  std::vector<std::string> onMessage(const std::string& text, bool allowed) {
    return on_message_ ? on_message_(text, allowed) : std::vector<std::string>{};
  }
  bool tokenOk(const http::request<http::string_body>& req, const std::string& query) const {
    if (options_.token.empty()) return true;
    if (sameSecret(queryValue(query, "token"), options_.token)) return true;
    const auto auth = req.find(http::field::authorization);
    return auth != req.end() && sameSecret(std::string(auth->value()), "Bearer " + options_.token);
  }
  std::atomic<std::int64_t> frames_queued{0}, frames_dropped{0}, http_errors{0};

 private:
  void doAccept();

  ViewServerOptions options_;
  SnapshotFn snapshot_;
  MessageFn on_message_;
  net::io_context ioc_{1};  // first member: destroyed last, after every socket
  tcp::acceptor acceptor_{ioc_};
  std::uint16_t port_ = 0;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::set<std::shared_ptr<WsSession>> sessions_;
  bool stopped_ = false;
};

namespace {

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, ViewServer::Impl& server, bool allowed)
      : ws_(std::move(socket)),
        server_(server),
        allowed_(allowed),
        queue_(server.options().queue_capacity) {}

  void start(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();  // the WebSocket's own timeouts apply
    websocket::stream_base::timeout t{};
    t.handshake_timeout = std::chrono::seconds(5);
    t.idle_timeout = std::chrono::milliseconds(
        static_cast<std::int64_t>(server_.options().idle_timeout_s * 1000.0));
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(server_.options().max_ws_message_bytes);
    ws_.text(true);
    ws_.async_accept(req, beast::bind_front_handler(&WsSession::onAccept, shared_from_this()));
  }

  // Any thread: queues the frame and wakes the writer; never waits for the socket.
  void enqueue(const Frame& frame) {
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::int64_t before = queue_.dropped();
      queue_.push(frame);
      server_.frames_queued += 1;
      server_.frames_dropped += queue_.dropped() - before;
      if (!writing_) writing_ = wake = true;
    }
    if (wake) net::post(ws_.get_executor(), [self = shared_from_this()] { self->writeNext(); });
  }

  void close() {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      beast::error_code ec;
      beast::get_lowest_layer(self->ws_).socket().close(ec);
    });
  }

 private:
  void onAccept(beast::error_code ec) {
    if (ec) return;
    server_.add(shared_from_this());
    for (const std::string& f : server_.snapshot()) {
      enqueue(std::make_shared<const std::string>(f));
    }
    doRead();
  }

  void writeNext() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::optional<Frame> next = queue_.pop();
      if (!next) {
        writing_ = false;
        return;
      }
      current_ = std::move(*next);
    }
    ws_.async_write(net::buffer(*current_),
                    beast::bind_front_handler(&WsSession::onWrite, shared_from_this()));
  }

  void onWrite(beast::error_code ec, std::size_t) {
    if (ec) {
      server_.remove(shared_from_this());
      return;
    }
    writeNext();
  }

  void doRead() {
    ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::onRead, shared_from_this()));
  }

  void onRead(beast::error_code ec, std::size_t) {
    if (ec) {  // closed, timed out, or a message over read_message_max (closed with 1009)
      server_.remove(shared_from_this());
      return;
    }
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    for (const std::string& f : server_.onMessage(text, allowed_)) {
      enqueue(std::make_shared<const std::string>(f));
    }
    doRead();
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  ViewServer::Impl& server_;
  bool allowed_;
  std::mutex mutex_;
  DropOldestQueue<Frame> queue_;
  bool writing_ = false;
  Frame current_;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, ViewServer::Impl& server)
      : stream_(std::move(socket)), server_(server) {}

  void start() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(server_.options().max_header_bytes));
    parser_->body_limit(server_.options().max_body_bytes);
    stream_.expires_after(std::chrono::seconds(10));
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::onRead, shared_from_this()));
  }

 private:
  void onRead(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout) {
      beast::error_code ignored;
      stream_.socket().close(ignored);
      return;
    }
    if (ec == http::error::header_limit)
      return reply(http::status::request_header_fields_too_large);
    if (ec == http::error::body_limit) return reply(http::status::payload_too_large);
    if (ec) return reply(http::status::bad_request);
    route(parser_->release());
  }

  void route(http::request<http::string_body> req) {
    const std::string target(req.target());
    const std::size_t q = target.find('?');
    const std::string path = target.substr(0, q);
    const std::string query = q == std::string::npos ? "" : target.substr(q + 1);
    if (req.method() != http::verb::get) return reply(http::status::method_not_allowed);
    if (!server_.tokenOk(req, query)) return reply(http::status::unauthorized);
    if (path == "/ws") {
      if (!websocket::is_upgrade(req)) return reply(http::status::bad_request);
      if (server_.clientCount() >= server_.options().max_clients) {
        return reply(http::status::service_unavailable);
      }
      std::make_shared<WsSession>(stream_.release_socket(), server_, true)->start(std::move(req));
      return;
    }
    if (path == "/" || path == "/index.html") {
      return reply(http::status::ok, "text/html; charset=utf-8", server_.options().index_html);
    }
    if (path == "/map.png" && !server_.options().map_png.empty()) {
      return reply(http::status::ok, "image/png", server_.options().map_png);
    }
    reply(http::status::not_found);
  }

  void reply(http::status status, const char* type = "text/plain; charset=utf-8",
             std::string body = {}) {
    if (static_cast<int>(status) >= 400) {
      server_.http_errors += 1;
      body = std::to_string(static_cast<int>(status)) + " " +
             std::string(http::obsolete_reason(status)) + "\n";
    }
    res_ = {};
    res_.result(status);
    res_.version(11);
    res_.set(http::field::server, "p3view");
    res_.set(http::field::content_type, type);
    res_.set(http::field::cache_control, "no-store");
    res_.set("X-Content-Type-Options", "nosniff");
    res_.keep_alive(false);
    res_.body() = std::move(body);
    res_.prepare_payload();
    http::async_write(stream_, res_, [self = shared_from_this()](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  ViewServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  http::response<http::string_body> res_;
};

}  // namespace

void ViewServer::Impl::start() {
  std::string host = options_.address;
  if (host == "localhost") host = "127.0.0.1";
  const std::string where = options_.address + ":" + std::to_string(options_.port);
  beast::error_code ec;
  const net::ip::address addr = net::ip::make_address(host, ec);
  if (ec) throw std::runtime_error("cannot listen on " + where + ": not an IP address");
  const tcp::endpoint endpoint(addr, options_.port);
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on " + where + ": " + ec.message());
  port_ = acceptor_.local_endpoint().port();
  doAccept();
  thread_ = std::thread([this] {
    for (;;) {
      try {
        ioc_.run();
        return;
      } catch (const std::exception& e) {  // a handler threw: that connection is lost only
        std::cerr << "p3view: server: " << e.what() << "\n";
      }
    }
  });
}

void ViewServer::Impl::doAccept() {
  acceptor_.async_accept(net::make_strand(ioc_), [this](beast::error_code ec, tcp::socket s) {
    if (ec == net::error::operation_aborted) return;
    if (!ec) std::make_shared<HttpSession>(std::move(s), *this)->start();
    doAccept();
  });
}

void ViewServer::Impl::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) return;
    stopped_ = true;
  }
  ioc_.stop();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  sessions_.clear();
}

void ViewServer::Impl::add(const std::shared_ptr<WsSession>& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!stopped_) sessions_.insert(s);
}

void ViewServer::Impl::remove(const std::shared_ptr<WsSession>& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  sessions_.erase(s);
}

void ViewServer::Impl::broadcast(const std::string& frame) {
  std::vector<std::shared_ptr<WsSession>> targets;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    targets.assign(sessions_.begin(), sessions_.end());
  }
  if (targets.empty()) return;
  const Frame f = std::make_shared<const std::string>(frame);
  for (const auto& s : targets) s->enqueue(f);
}

ViewServerStats ViewServer::Impl::stats() const {
  ViewServerStats s;
  s.clients = clientCount();
  s.frames_queued = frames_queued.load();
  s.frames_dropped = frames_dropped.load();
  s.http_errors = http_errors.load();
  return s;
}

ViewServer::ViewServer(ViewServerOptions options, SnapshotFn snapshot, MessageFn on_message)
    : impl_(
          std::make_unique<Impl>(std::move(options), std::move(snapshot), std::move(on_message))) {
  impl_->start();
}

ViewServer::~ViewServer() {
  stop();
}

std::uint16_t ViewServer::port() const noexcept {
  return impl_->port();
}
void ViewServer::broadcast(const std::string& frame) {
  impl_->broadcast(frame);
}
ViewServerStats ViewServer::stats() const {
  return impl_->stats();
}
void ViewServer::stop() {
  impl_->stop();
}

bool isLoopbackAddress(const std::string& address) {
  if (address == "localhost") return true;
  beast::error_code ec;
  const net::ip::address a = net::ip::make_address(address, ec);
  return !ec && a.is_loopback();
}

void parseListen(const std::string& listen, std::string& host, std::uint16_t& port) {
  const std::size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size()) {
    throw std::invalid_argument("'" + listen + "' is not HOST:PORT");
  }
  host = listen.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  const std::string p = listen.substr(colon + 1);
  if (p.find_first_not_of("0123456789") != std::string::npos || p.size() > 5 ||
      std::stoi(p) > 65535) {
    throw std::invalid_argument("'" + p + "' is not a port (0..65535)");
  }
  port = static_cast<std::uint16_t>(std::stoi(p));
  if (!isLoopbackAddress(host)) {
    beast::error_code ec;
    net::ip::make_address(host, ec);
    if (ec) throw std::invalid_argument("'" + host + "' is not an IP address");
  }
}

}  // namespace p3dx::view
