// The server over loopback TCP in-process: what a browser gets, what a bad or slow client gets.

#include "p3dx/view/view_server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "ws_client.hpp"

namespace p3dx::view {
namespace {

using test::get;
using test::httpExchange;
using test::statusCode;
using test::WsClient;

ViewServerOptions options(const std::string& token = "") {
  ViewServerOptions o;
  o.port = 0;
  o.token = token;
  o.index_html = "<html>the page</html>";
  return o;
}

std::unique_ptr<ViewServer> makeServer(ViewServerOptions o) {
  return std::make_unique<ViewServer>(
      o, [] { return std::vector<std::string>{"{\"type\":\"hello\"}"}; },
      [](const std::string& text, bool) { return std::vector<std::string>{"echo:" + text}; });
}

// Waits until @p pred holds (the server's thread works on its own).
template <class Pred>
bool eventually(Pred pred, double timeout_s = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

TEST(ViewServer, ServesThePageAndRefusesTheRest) {
  auto s = makeServer(options());
  const std::string page = httpExchange(s->port(), get("/"));
  EXPECT_EQ(statusCode(page), 200);
  EXPECT_NE(page.find("<html>the page</html>"), std::string::npos);
  EXPECT_NE(page.find("Content-Type: text/html"), std::string::npos);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/index.html"))), 200);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/etc/passwd"))), 404);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/../index.html"))), 404);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/map.png"))), 404);  // no map given
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/ws"))), 400);       // not an upgrade
  EXPECT_EQ(statusCode(httpExchange(s->port(),
                                    "POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\n\r\nhi")),
            405);
  EXPECT_EQ(statusCode(httpExchange(s->port(), "NOT HTTP AT ALL\r\n\r\n")), 400);
  EXPECT_EQ(
      statusCode(httpExchange(s->port(), get("/", "X-Big: " + std::string(20000, 'a') + "\r\n"))),
      431);
  EXPECT_EQ(statusCode(httpExchange(s->port(),
                                    "GET / HTTP/1.1\r\nHost: x\r\nContent-Length: "
                                    "100000\r\n\r\n" +
                                        std::string(100000, 'b'))),
            413);
  EXPECT_GE(s->stats().http_errors, 8);
}

TEST(ViewServer, ServesTheMapWhenGiven) {
  ViewServerOptions o = options();
  o.map_png = std::string("\x89PNG fake", 9);
  auto s = makeServer(o);
  const std::string r = httpExchange(s->port(), get("/map.png"));
  EXPECT_EQ(statusCode(r), 200);
  EXPECT_NE(r.find("Content-Type: image/png"), std::string::npos);
}

TEST(ViewServer, TokenRequiredForEveryPathWhenSet) {
  auto s = makeServer(options("s3cret"));
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/"))), 401);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/?token=wrong"))), 401);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/?token=s3cre"))), 401);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/?token=s3cret"))), 200);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/", "Authorization: Bearer s3cret\r\n"))), 200);
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/nothing?token=s3cret"))), 404);
  WsClient refused(s->port(), "/ws");
  EXPECT_EQ(refused.status(), 401);
  EXPECT_EQ(s->stats().clients, 0u);
  WsClient allowed(s->port(), "/ws?token=s3cret");
  EXPECT_EQ(allowed.status(), 101);
  EXPECT_EQ(allowed.readText().value_or(""), "{\"type\":\"hello\"}");
}

TEST(ViewServer, StreamsSnapshotThenBroadcastsAndAnswersMessages) {
  auto s = makeServer(options());
  WsClient c(s->port());
  ASSERT_EQ(c.status(), 101);
  EXPECT_EQ(c.readText().value_or(""), "{\"type\":\"hello\"}");
  ASSERT_TRUE(eventually([&] { return s->stats().clients == 1; }));
  s->broadcast("frame 1");
  s->broadcast(std::string(100000, 'x'));  // larger than one WebSocket frame
  EXPECT_EQ(c.readText().value_or(""), "frame 1");
  EXPECT_EQ(c.readText().value_or("").size(), 100000u);
  c.sendText("{\"type\":\"command\"}");
  EXPECT_EQ(c.readText().value_or(""), "echo:{\"type\":\"command\"}");
}

TEST(ViewServer, OversizedMessageFromAPageClosesItWith1009) {
  auto s = makeServer(options());
  WsClient c(s->port());
  ASSERT_EQ(c.status(), 101);
  ASSERT_TRUE(c.readText());  // hello
  c.sendText(std::string(100000, '{'));
  while (c.readText()) {
  }
  EXPECT_EQ(c.closeCode(), 1009);  // "message too big" (RFC 6455 7.4.1)
  EXPECT_TRUE(eventually([&] { return s->stats().clients == 0; }));
}

TEST(ViewServer, TooManyClientsGet503) {
  ViewServerOptions o = options();
  o.max_clients = 2;
  auto s = makeServer(o);
  WsClient a(s->port()), b(s->port());
  ASSERT_EQ(a.status(), 101);
  ASSERT_EQ(b.status(), 101);
  ASSERT_TRUE(eventually([&] { return s->stats().clients == 2; }));
  WsClient c(s->port());
  EXPECT_EQ(c.status(), 503);
}

// A client that upgrades and then never reads: its queue stays bounded (the oldest frames go),
// broadcast() keeps returning, and a reading client and plain HTTP are served meanwhile.
TEST(ViewServer, StalledClientNeverBlocksBroadcastOrOthers) {
  ViewServerOptions o = options();
  o.queue_capacity = 8;
  auto s = makeServer(o);
  WsClient stalled(s->port());
  ASSERT_EQ(stalled.status(), 101);
  WsClient reader(s->port());
  ASSERT_EQ(reader.status(), 101);
  ASSERT_TRUE(eventually([&] { return s->stats().clients == 2; }));

  std::atomic<bool> got_last{false};
  std::thread read([&] {
    while (auto m = reader.readText()) {
      if (*m == "last") {
        got_last = true;
        return;
      }
    }
  });
  const std::string big(64 * 1024, 'y');
  for (int i = 0; i < 2000; ++i) s->broadcast(big);  // 128 MB: far past any socket buffer
  s->broadcast("last");
  EXPECT_EQ(statusCode(httpExchange(s->port(), get("/"))), 200);
  read.join();
  EXPECT_TRUE(got_last);
  const ViewServerStats st = s->stats();
  EXPECT_GT(st.frames_dropped, 0);
  EXPECT_EQ(st.frames_queued, 2 * 2001 + 2);  // every frame offered to both, + the 2 hellos
}

TEST(ViewServer, BadAddressIsAClearError) {
  ViewServerOptions o = options();
  o.address = "not-an-address";
  EXPECT_THROW(makeServer(o), std::runtime_error);
  auto a = makeServer(options());
  o = options();
  o.port = a->port();  // taken
  EXPECT_THROW(makeServer(o), std::runtime_error);
}

TEST(ViewServer, ListenParsingAndLoopback) {
  std::string host;
  std::uint16_t port = 0;
  parseListen("127.0.0.1:8080", host, port);
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 8080);
  parseListen("[::1]:0", host, port);
  EXPECT_EQ(host, "::1");
  EXPECT_THROW(parseListen("8080", host, port), std::invalid_argument);
  EXPECT_THROW(parseListen("127.0.0.1:99999", host, port), std::invalid_argument);
  EXPECT_THROW(parseListen("example.org:80", host, port), std::invalid_argument);
  EXPECT_TRUE(isLoopbackAddress("127.0.0.1"));
  EXPECT_TRUE(isLoopbackAddress("127.1.2.3"));
  EXPECT_TRUE(isLoopbackAddress("::1"));
  EXPECT_TRUE(isLoopbackAddress("localhost"));
  EXPECT_FALSE(isLoopbackAddress("0.0.0.0"));
  EXPECT_FALSE(isLoopbackAddress("192.168.1.2"));
}

}  // namespace
}  // namespace p3dx::view
