// ece_foxglove_ws against a small Beast client: handshake, serverInfo / advertise, subscribe,
// exact messageData bytes, unsubscribe, bad input, removeChannel, the slow-client bound, stop.
// Loopback (127.0.0.1) and ephemeral ports only.
#include "common/foxglove_ws/server.hpp"

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;
using ece::foxglove_ws::ChannelId;
using ece::foxglove_ws::ChannelSpec;
using ece::foxglove_ws::Server;
using ece::foxglove_ws::ServerOptions;
using namespace std::chrono_literals;

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

// A blocking WebSocket client whose every operation has a deadline (a hang fails the test, it
// does not stall it). Not thread-safe.
class Client {
 public:
  struct Frame {
    bool binary = false;
    std::string data;
  };

  // Connects to 127.0.0.1:port and offers `subprotocols` (a Sec-WebSocket-Protocol value; empty:
  // none). A refused upgrade fails with the HTTP status and body.
  static ece::Result<std::unique_ptr<Client>> connect(std::uint16_t port, const std::string& subprotocols,
                                                      std::optional<int> receive_buffer = std::nullopt) {
    auto c = std::unique_ptr<Client>(new Client());
    beast::error_code ec;
    auto& sock = beast::get_lowest_layer(c->ws_).socket();
    sock.open(tcp::v4(), ec);
    if (!ec) sock.set_option(tcp::no_delay(true), ec);
    if (!ec && receive_buffer) sock.set_option(asio::socket_base::receive_buffer_size(*receive_buffer), ec);
    if (ec) return ece::Result<std::unique_ptr<Client>>::fail("socket: " + ec.message());
    ec = c->run([&](auto done) {
      beast::get_lowest_layer(c->ws_).async_connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port), done);
    });
    if (ec) return ece::Result<std::unique_ptr<Client>>::fail("connect: " + ec.message());
    c->ws_.set_option(websocket::stream_base::decorator([subprotocols](websocket::request_type& req) {
      if (!subprotocols.empty()) req.set(http::field::sec_websocket_protocol, subprotocols);
    }));
    websocket::response_type res;
    ec = c->run([&](auto done) { c->ws_.async_handshake(res, "127.0.0.1", "/", done); });
    if (ec) {
      return ece::Result<std::unique_ptr<Client>>::fail("handshake: " + ec.message() + " (HTTP " +
                                                        std::to_string(res.result_int()) + ": " + res.body() + ")");
    }
    c->subprotocol_ = std::string(res[http::field::sec_websocket_protocol]);
    return ece::Result<std::unique_ptr<Client>>::ok(std::move(c));
  }

  const std::string& subprotocol() const { return subprotocol_; }

  ece::Result<Frame> read(std::chrono::milliseconds timeout = 5s) {
    buffer_.clear();
    beast::error_code ec = run([&](auto done) { ws_.async_read(buffer_, done); }, timeout);
    if (ec) return ece::Result<Frame>::fail("read: " + ec.message());
    return ece::Result<Frame>::ok({!ws_.got_text(), beast::buffers_to_string(buffer_.data())});
  }

  // The next text message as JSON; fails on a binary one.
  json readJson(std::chrono::milliseconds timeout = 5s) {
    auto f = read(timeout);
    if (!f) throw ece::Error(f.error());
    if (f->binary) throw ece::Error("expected a text message, got a binary one of " + std::to_string(f->data.size()));
    return json::parse(f->data);
  }

  // The next text message with this op, skipping binary frames and other ops.
  json readOp(const std::string& op, std::chrono::milliseconds timeout = 5s) {
    for (;;) {
      auto f = read(timeout);
      if (!f) throw ece::Error("waiting for op " + op + ": " + f.error());
      if (f->binary) continue;
      json j = json::parse(f->data);
      if (j.value("op", "") == op) return j;
    }
  }

  ece::Status send(const std::string& data, bool binary = false) {
    ws_.binary(binary);
    beast::error_code ec = run([&](auto done) { ws_.async_write(asio::buffer(data), done); });
    return ec ? ece::Status::fail("write: " + ec.message()) : ece::Status::ok();
  }
  ece::Status sendJson(const json& j) { return send(j.dump()); }

  // Ops are handled in order: once the status for an unknown op arrives, everything sent before
  // it has taken effect.
  void barrier() {
    ASSERT_TRUE(sendJson({{"op", "barrier"}}));
    for (;;) {
      json j = readOp("status");
      if (j["message"].get<std::string>().find("barrier") != std::string::npos) return;
    }
  }

 private:
  Client() : ws_(ioc_) {}

  template <class Start>
  beast::error_code run(Start start, std::chrono::milliseconds timeout = 5s) {
    beast::error_code result = asio::error::would_block;
    beast::get_lowest_layer(ws_).expires_after(timeout);
    start([&result](beast::error_code ec, auto&&...) { result = ec; });
    ioc_.restart();
    ioc_.run();
    return result;
  }

  asio::io_context ioc_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::string subprotocol_;
};

ServerOptions testOptions() {
  ServerOptions o;
  o.host = "127.0.0.1";
  o.port = 0;
  o.name = "test server";
  return o;
}

ChannelSpec idlChannel(const std::string& topic = "ece/graph") {
  return {.topic = topic,
          .encoding = "cdr",
          .schema_name = "ece::EceGraph",
          .schema = bytes("module ece { struct EceGraph { long n; }; };"),
          .schema_encoding = "omgidl"};
}

std::unique_ptr<Client> connected(const Server& server) {
  auto c = Client::connect(server.port(), ece::foxglove_ws::kSubprotocol);
  if (!c) throw ece::Error(c.error());
  return std::move(*c);
}

// serverInfo and the first advertise, which every connection starts with.
json handshakeAdvertise(Client& c) {
  json info = c.readJson();
  EXPECT_EQ(info["op"], "serverInfo");
  json advertise = c.readJson();
  EXPECT_EQ(advertise["op"], "advertise");
  return advertise;
}

std::string messageData(std::uint32_t subscription, std::uint64_t t, const std::string& payload) {
  std::string out(1, '\x01');
  for (int i = 0; i < 4; ++i) out += static_cast<char>((subscription >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) out += static_cast<char>((t >> (8 * i)) & 0xff);
  return out + payload;
}

void waitFor(const std::function<bool()>& condition) {
  for (int i = 0; i < 500 && !condition(); ++i) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(condition());
}

TEST(FoxgloveWs, Base64) {
  auto b = [](const std::string& s) {
    return ece::foxglove_ws::base64Encode(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  };
  EXPECT_EQ(b(""), "");
  EXPECT_EQ(b("f"), "Zg==");
  EXPECT_EQ(b("fo"), "Zm8=");
  EXPECT_EQ(b("foo"), "Zm9v");
  EXPECT_EQ(b("foobar"), "Zm9vYmFy");
  EXPECT_EQ(b(std::string("\xff\x00\xfe", 3)), "/wD+");
}

TEST(FoxgloveWs, HandshakeNegotiatesTheSubprotocolAndSendsServerInfoAndAdvertise) {
  ServerOptions o = testOptions();
  o.metadata = {{"robot", "sim"}};
  Server server(o);
  auto graph = server.addChannel(idlChannel());
  ASSERT_TRUE(graph) << graph.error();
  std::vector<std::uint8_t> descriptor = {0x0a, 0x00, 0xff, 0x80, 0x01};  // not UTF-8: must travel as base64
  auto proto = server.addChannel({.topic = "ece/scene",
                                  .encoding = "protobuf",
                                  .schema_name = "foxglove.SceneUpdate",
                                  .schema = descriptor,
                                  .schema_encoding = "protobuf"});
  ASSERT_TRUE(proto) << proto.error();
  ASSERT_TRUE(server.start());
  ASSERT_NE(server.port(), 0);

  // Offered among others, with odd spacing: still found, and only it is selected.
  auto c = Client::connect(server.port(), "other.v2 ,  foxglove.websocket.v1");
  ASSERT_TRUE(c) << c.error();
  EXPECT_EQ((*c)->subprotocol(), "foxglove.websocket.v1");
  json info = (*c)->readJson();
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "test server");
  EXPECT_EQ(info["capabilities"], json::array());
  EXPECT_FALSE(info.contains("supportedEncodings"));
  EXPECT_EQ(info["metadata"], (json{{"robot", "sim"}}));
  EXPECT_TRUE(info["sessionId"].is_string() && !info["sessionId"].get<std::string>().empty());

  json advertise = (*c)->readJson();
  ASSERT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), 2u);
  const json& a = advertise["channels"][0];
  EXPECT_EQ(a["id"], *graph);
  EXPECT_EQ(a["topic"], "ece/graph");
  EXPECT_EQ(a["encoding"], "cdr");
  EXPECT_EQ(a["schemaName"], "ece::EceGraph");
  EXPECT_EQ(a["schemaEncoding"], "omgidl");
  EXPECT_EQ(a["schema"], "module ece { struct EceGraph { long n; }; };");
  const json& p = advertise["channels"][1];
  EXPECT_EQ(p["id"], *proto);
  EXPECT_EQ(p["schemaEncoding"], "protobuf");
  EXPECT_EQ(p["schema"], "CgD/gAE=");
  EXPECT_EQ(server.clients(), 1u);
}

TEST(FoxgloveWs, AClientThatDoesNotOfferTheSubprotocolIsRefusedWithTheReason) {
  Server server(testOptions());
  ASSERT_TRUE(server.start());
  auto none = Client::connect(server.port(), "");
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().find("HTTP 400"), std::string::npos) << none.error();
  EXPECT_NE(none.error().find("must offer the WebSocket subprotocol foxglove.websocket.v1"), std::string::npos)
      << none.error();
  auto other = Client::connect(server.port(), "chat.v1");
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().find("it offered 'chat.v1'"), std::string::npos) << other.error();

  // Plain HTTP (a browser pointed at the port) gets a 400 with an explanation, too.
  asio::io_context ioc;
  tcp::socket sock(ioc);
  sock.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  http::request<http::empty_body> req(http::verb::get, "/", 11);
  req.set(http::field::host, "127.0.0.1");
  http::write(sock, req);
  beast::flat_buffer buf;
  http::response<http::string_body> res;
  http::read(sock, buf, res);
  EXPECT_EQ(res.result(), http::status::bad_request);
  EXPECT_NE(res.body().find("connect with a WebSocket client"), std::string::npos) << res.body();

  // The server still serves a proper client.
  auto good = Client::connect(server.port(), ece::foxglove_ws::kSubprotocol);
  ASSERT_TRUE(good) << good.error();
  EXPECT_EQ((*good)->readJson()["op"], "serverInfo");
}

TEST(FoxgloveWs, SubscribeDeliversExactBytesAndUnsubscribeStopsThem) {
  Server server(testOptions());
  auto a = server.addChannel(idlChannel("a"));
  auto b = server.addChannel(idlChannel("b"));
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(server.start());
  auto c = connected(server);
  handshakeAdvertise(*c);
  EXPECT_FALSE(server.hasSubscribers(*a));

  ASSERT_TRUE(
      c->sendJson({{"op", "subscribe"},
                   {"subscriptions", {{{"id", 7}, {"channelId", *a}}, {{"id", 0x01020304}, {"channelId", *b}}}}}));
  c->barrier();
  EXPECT_TRUE(server.hasSubscribers(*a));
  EXPECT_TRUE(server.hasSubscribers(*b));

  const std::uint64_t t = 0x0123456789abcdefULL;  // every byte distinct: catches a byte-order slip
  const std::string payload("\x00\x01\xfe\xff payload", 12);
  server.publish(*a, t, bytes(payload));
  server.publish(*b, 42, nullptr, 0);  // an empty payload is a message too
  auto f1 = c->read();
  ASSERT_TRUE(f1) << f1.error();
  EXPECT_TRUE(f1->binary);
  EXPECT_EQ(f1->data, messageData(7, t, payload));
  auto f2 = c->read();
  ASSERT_TRUE(f2) << f2.error();
  EXPECT_EQ(f2->data, messageData(0x01020304, 42, ""));

  ASSERT_TRUE(c->sendJson({{"op", "unsubscribe"}, {"subscriptionIds", {7}}}));
  c->barrier();
  EXPECT_FALSE(server.hasSubscribers(*a));
  server.publish(*a, 1, bytes("must not arrive"));
  server.publish(*b, 2, bytes("after"));
  auto f3 = c->read();
  ASSERT_TRUE(f3) << f3.error();
  EXPECT_EQ(f3->data, messageData(0x01020304, 2, "after"));  // the message on a never came
  waitFor([&] { return server.stats().messages_sent == 3; });

  // After unsubscribing, the id may be used again.
  ASSERT_TRUE(c->sendJson({{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", *a}}}}}));
  c->barrier();
  server.publish(*a, 3, bytes("again"));
  auto f4 = c->read();
  ASSERT_TRUE(f4) << f4.error();
  EXPECT_EQ(f4->data, messageData(7, 3, "again"));
}

TEST(FoxgloveWs, PublishWithoutSubscribersIsANoOp) {
  Server server(testOptions());
  auto a = server.addChannel(idlChannel());
  ASSERT_TRUE(a);
  server.publish(*a, 1, bytes("before start"));  // no clients, not even started
  ASSERT_TRUE(server.start());
  auto c = connected(server);
  handshakeAdvertise(*c);
  std::vector<std::uint8_t> big(1 << 20, 0x5a);
  for (int i = 0; i < 1000; ++i) server.publish(*a, i, big);  // 1 GB if it were copied per call
  server.publish(9999, 1, big);                               // unknown channel: ignored
  c->barrier();                                               // nothing binary arrived before the reply
  waitFor([&] { return server.stats().queued_bytes == 0; });  // the reply's write has completed
  auto s = server.stats();
  EXPECT_EQ(s.messages_sent, 0u);
  EXPECT_EQ(s.messages_dropped, 0u);
}

TEST(FoxgloveWs, BadClientInputGetsAStatusNamingTheProblemAndTheConnectionStays) {
  Server server(testOptions());
  auto a = server.addChannel(idlChannel());
  ASSERT_TRUE(a);
  ASSERT_TRUE(server.start());
  auto bad = connected(server);
  auto other = connected(server);
  handshakeAdvertise(*bad);
  handshakeAdvertise(*other);
  ASSERT_TRUE(other->sendJson({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", *a}}}}}));
  other->barrier();

  auto expectStatus = [&](const std::string& sent, int level, const std::string& part) {
    ASSERT_TRUE(bad->send(sent));
    json j = bad->readJson();
    EXPECT_EQ(j["op"], "status") << sent;
    EXPECT_EQ(j["level"], level) << sent;
    EXPECT_NE(j["message"].get<std::string>().find(part), std::string::npos)
        << "sent " << sent << "\ngot " << j["message"];
  };
  expectStatus("{not json", 2, "not valid JSON: parse error at line 1, column ");
  expectStatus("[1,2]", 2, "not a JSON object");
  expectStatus(R"({"subscriptions": []})", 2, "op: missing");
  expectStatus(R"({"op": 5})", 2, "op: expected a string, got 5");
  expectStatus(R"({"op": "fly"})", 2, "op \"fly\" is unknown");
  expectStatus(R"({"op": "getParameters", "parameterNames": []})", 2, "op 'getParameters' is not supported");
  expectStatus(R"({"op": "subscribe"})", 2, "subscribe.subscriptions: expected an array");
  expectStatus(R"({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 999}]})", 2,
               "subscribe.subscriptions[0].channelId: no channel 999 is advertised");
  expectStatus(R"({"op": "subscribe", "subscriptions": [{"id": -1, "channelId": 1}]})", 2,
               "subscribe.subscriptions[0].id: expected an unsigned 32-bit integer, got -1");
  expectStatus(R"({"op": "subscribe", "subscriptions": [{"id": 1.5, "channelId": 1}]})", 2,
               "subscriptions[0].id: expected an unsigned 32-bit integer, got 1.5");
  expectStatus(R"({"op": "subscribe", "subscriptions": [{"id": 4294967296, "channelId": 1}]})", 2,
               "subscriptions[0].id: expected an unsigned 32-bit integer");
  expectStatus(R"({"op": "subscribe", "subscriptions": [{"channelId": 1}]})", 2, "subscriptions[0].id: missing");
  expectStatus(R"({"op": "subscribe", "subscriptions": [3]})", 2, "subscriptions[0]: expected an object");
  expectStatus(R"({"op": "unsubscribe", "subscriptionIds": [77]})", 1,
               "unsubscribe.subscriptionIds[0]: no subscription 77");
  expectStatus(R"({"op": "unsubscribe", "subscriptionIds": ["x"]})", 2, "subscriptionIds[0]: expected an unsigned");
  ASSERT_TRUE(bad->send(std::string("\x01\x00\x00\x00\x00zz", 7), true));
  json bin = bad->readJson();
  EXPECT_EQ(bin["level"], 2);
  EXPECT_NE(bin["message"].get<std::string>().find("binary message (opcode 0x01) refused"), std::string::npos)
      << bin["message"];

  // A reused subscription id and a second subscription on one channel: refused, the good entry
  // of the same request takes effect.
  auto b = server.addChannel(idlChannel("b"));
  ASSERT_TRUE(b);
  EXPECT_EQ(bad->readOp("advertise")["channels"][0]["id"], *b);
  EXPECT_EQ(other->readOp("advertise")["channels"][0]["id"], *b);
  ASSERT_TRUE(bad->sendJson(
      {{"op", "subscribe"},
       {"subscriptions",
        {{{"id", 5}, {"channelId", *a}}, {{"id", 5}, {"channelId", *b}}, {{"id", 6}, {"channelId", *a}}}}}));
  json dup = bad->readJson();
  EXPECT_NE(
      dup["message"].get<std::string>().find("subscribe.subscriptions[1].id: subscription id 5 is already in use"),
      std::string::npos)
      << dup["message"];
  json twice = bad->readJson();
  EXPECT_NE(twice["message"].get<std::string>().find("subscribe.subscriptions[2].channelId: channel " +
                                                     std::to_string(*a) + " is already subscribed"),
            std::string::npos)
      << twice["message"];

  // Both connections still work.
  server.publish(*a, 10, bytes("x"));
  auto fb = bad->read();
  ASSERT_TRUE(fb) << fb.error();
  EXPECT_EQ(fb->data, messageData(5, 10, "x"));
  auto fo = other->read();
  ASSERT_TRUE(fo) << fo.error();
  EXPECT_EQ(fo->data, messageData(1, 10, "x"));
  EXPECT_EQ(server.clients(), 2u);
}

TEST(FoxgloveWs, AddAndRemoveChannelAdvertiseAndUnadvertiseToConnectedClients) {
  Server server(testOptions());
  ASSERT_TRUE(server.start());
  auto c = connected(server);
  EXPECT_EQ(handshakeAdvertise(*c)["channels"], json::array());  // an advertise even without channels

  auto a = server.addChannel(idlChannel("late"));
  ASSERT_TRUE(a) << a.error();
  json adv = c->readJson();
  ASSERT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["topic"], "late");

  ASSERT_TRUE(c->sendJson({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", *a}}}}}));
  c->barrier();
  ASSERT_TRUE(server.hasSubscribers(*a));
  ASSERT_TRUE(server.removeChannel(*a));
  json un = c->readJson();
  EXPECT_EQ(un, (json{{"op", "unadvertise"}, {"channelIds", {*a}}}));
  EXPECT_FALSE(server.hasSubscribers(*a));
  server.publish(*a, 1, bytes("gone"));  // ignored

  // The subscription ended with the channel: its id is free again.
  auto b = server.addChannel(idlChannel("next"));
  ASSERT_TRUE(b);
  EXPECT_NE(*b, *a);  // ids are not reused
  EXPECT_EQ(c->readJson()["op"], "advertise");
  ASSERT_TRUE(c->sendJson({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", *b}}}}}));
  c->barrier();
  server.publish(*b, 5, bytes("next"));
  auto f = c->read();
  ASSERT_TRUE(f) << f.error();
  EXPECT_EQ(f->data, messageData(1, 5, "next"));

  auto missing = server.removeChannel(12345);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error(), "removeChannel: no channel 12345");
}

TEST(FoxgloveWs, AddChannelRefusesBadSpecs) {
  Server server(testOptions());
  auto empty = server.addChannel({.topic = "", .encoding = "cdr"});
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error(), "addChannel: topic is empty");
  auto noenc = server.addChannel({.topic = "t", .encoding = ""});
  ASSERT_FALSE(noenc);
  EXPECT_NE(noenc.error().find("addChannel('t'): encoding is empty"), std::string::npos);
  auto binary_text =
      server.addChannel({.topic = "t", .encoding = "cdr", .schema = {0xff, 0xfe}, .schema_encoding = "omgidl"});
  ASSERT_FALSE(binary_text);
  EXPECT_NE(binary_text.error().find("must be UTF-8"), std::string::npos) << binary_text.error();
  EXPECT_NE(binary_text.error().find("'omgidl'"), std::string::npos) << binary_text.error();
}

TEST(FoxgloveWs, ASlowClientIsBoundedAndDropsWithOneWarningWhilePublishNeverBlocks) {
  ServerOptions o = testOptions();
  o.max_queue_bytes = 256 << 10;
  Server server(o);
  auto a = server.addChannel(idlChannel());
  ASSERT_TRUE(a);
  ASSERT_TRUE(server.start());
  // A small receive buffer, so that the kernel cannot swallow what the queue should hold.
  auto c = Client::connect(server.port(), ece::foxglove_ws::kSubprotocol, 16 << 10);
  ASSERT_TRUE(c) << c.error();
  Client& slow = **c;
  handshakeAdvertise(slow);
  ASSERT_TRUE(slow.sendJson({{"op", "subscribe"}, {"subscriptions", {{{"id", 3}, {"channelId", *a}}}}}));
  waitFor([&] { return server.hasSubscribers(*a); });

  const std::size_t message = 16 << 10;
  const int count = 2000;  // 32 MiB: far more than the queue and the socket buffers hold
  std::vector<std::uint8_t> payload(message);
  std::size_t max_queued = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    payload[0] = static_cast<std::uint8_t>(i);
    server.publish(*a, static_cast<std::uint64_t>(i), payload);
    max_queued = std::max(max_queued, server.stats().queued_bytes);
  }
  const auto publish_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(publish_s, 10.0) << "publish() must not wait for a slow client";
  // The bound, plus the drop warning (a few hundred bytes).
  EXPECT_LE(max_queued, o.max_queue_bytes + 1024);
  const auto dropped = server.stats().messages_dropped;
  EXPECT_GT(dropped, 0u);

  // Now read everything: what was not dropped arrives in order, with exactly one warning.
  auto done = server.addChannel(idlChannel("done"));  // advertise: the end marker
  ASSERT_TRUE(done);
  std::uint64_t received = 0;
  int warnings = 0;
  long last = -1;
  for (;;) {
    auto f = slow.read(10s);
    ASSERT_TRUE(f) << f.error();
    if (f->binary) {
      ASSERT_EQ(f->data.size(), 13 + message);
      const long index = static_cast<unsigned char>(f->data[5]) | (static_cast<unsigned char>(f->data[6]) << 8);
      EXPECT_GT(index, last);
      last = index;
      ++received;
      continue;
    }
    json j = json::parse(f->data);
    if (j["op"] == "advertise") break;
    ASSERT_EQ(j["op"], "status");
    EXPECT_EQ(j["level"], 1);
    EXPECT_NE(j["message"].get<std::string>().find("send queue full"), std::string::npos) << j["message"];
    ++warnings;
  }
  EXPECT_EQ(warnings, 1);
  EXPECT_EQ(received + dropped, static_cast<std::uint64_t>(count));
  waitFor([&] { return server.stats().queued_bytes == 0; });
  EXPECT_EQ(server.stats().messages_sent, received);

  // The client caught up; overflowing again drops again, without a second warning.
  const auto before = server.stats().messages_dropped;
  for (int i = 0; i < count; ++i) server.publish(*a, static_cast<std::uint64_t>(count + i), payload);
  EXPECT_GT(server.stats().messages_dropped, before);
  auto end = server.addChannel(idlChannel("end"));
  ASSERT_TRUE(end);
  for (;;) {
    auto f = slow.read(10s);
    ASSERT_TRUE(f) << f.error();
    if (f->binary) continue;
    json j = json::parse(f->data);
    ASSERT_NE(j["op"], "status") << j;
    if (j["op"] == "advertise") break;
  }
}

TEST(FoxgloveWs, StopClosesClientsEvenASlowOneAndJoins) {
  ServerOptions o = testOptions();
  o.max_queue_bytes = 1 << 20;
  std::atomic<int> connects{0};
  o.log = [&](const std::string& line) {
    if (line.find("connected") != std::string::npos) ++connects;
  };
  auto server = std::make_unique<Server>(o);
  auto a = server->addChannel(idlChannel());
  ASSERT_TRUE(a);
  ASSERT_TRUE(server->start());
  auto reader = connected(*server);
  auto c = Client::connect(server->port(), ece::foxglove_ws::kSubprotocol, 16 << 10);
  ASSERT_TRUE(c) << c.error();
  handshakeAdvertise(**c);
  ASSERT_TRUE((*c)->sendJson({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", *a}}}}}));
  waitFor([&] { return server->hasSubscribers(*a); });
  std::vector<std::uint8_t> payload(64 << 10);
  for (int i = 0; i < 200; ++i) server->publish(*a, i, payload);  // the slow client's writes are stuck now
  EXPECT_EQ(connects.load(), 2);

  // A client that reads answers the close frame ("going away"): a clean close on both ends.
  handshakeAdvertise(*reader);
  std::string reader_end;
  std::thread reading([&] {
    auto f = reader->read(10s);
    reader_end = f ? "a message" : f.error();
  });
  const auto t0 = std::chrono::steady_clock::now();
  server->stop();  // the slow client is cut off after the grace period
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  reading.join();
  EXPECT_NE(reader_end.find("The WebSocket stream was gracefully closed at both endpoints"), std::string::npos)
      << reader_end;
  EXPECT_LT(stop_s, 3.0);
  EXPECT_EQ(server->port(), 0);
  EXPECT_EQ(server->clients(), 0u);
  EXPECT_EQ(server->stats().queued_bytes, 0u);

  // Channels stay; a restart serves them again.
  ASSERT_TRUE(server->start());
  auto again = connected(*server);
  EXPECT_EQ(handshakeAdvertise(*again)["channels"].size(), 1u);
  server.reset();  // the destructor stops
}

TEST(FoxgloveWs, PortInUseAndBadHostFailNamingTheAddress) {
  Server first(testOptions());
  ASSERT_TRUE(first.start());
  ServerOptions o = testOptions();
  o.port = first.port();
  Server second(o);
  auto s = second.start();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), "cannot listen on 127.0.0.1:" + std::to_string(first.port()) + ": Address already in use");
  EXPECT_EQ(second.port(), 0);

  auto twice = first.start();
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().find("already started"), std::string::npos);

  o.host = "robot.local";
  Server third(o);
  auto h = third.start();
  ASSERT_FALSE(h);
  EXPECT_NE(h.error().find("cannot listen on robot.local:"), std::string::npos) << h.error();
  EXPECT_NE(h.error().find("not an IP address"), std::string::npos) << h.error();
}

TEST(FoxgloveWs, ConcurrentPublishersAndClientChurnDoNotCrash) {
  Server server(testOptions());
  auto a = server.addChannel(idlChannel("a"));
  auto b = server.addChannel(idlChannel("b"));
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(server.start());
  std::atomic<bool> run{true};
  std::vector<std::thread> publishers;
  for (int t = 0; t < 3; ++t) {
    publishers.emplace_back([&, t] {
      std::vector<std::uint8_t> p(100, static_cast<std::uint8_t>(t));
      for (std::uint64_t i = 0; run; ++i) {
        server.publish(t % 2 ? *a : *b, i, p);
        if (i % 64 == 0) std::this_thread::yield();
      }
    });
  }
  for (int round = 0; round < 10; ++round) {
    auto c = connected(server);
    handshakeAdvertise(*c);
    ASSERT_TRUE(c->sendJson(
        {{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", *a}}, {{"id", 2}, {"channelId", *b}}}}}));
    int got = 0;
    while (got < 20) {
      auto f = c->read();
      ASSERT_TRUE(f) << f.error();
      if (f->binary) ++got;
    }
    if (round % 3 == 0) {
      auto extra = server.addChannel(idlChannel("extra"));
      ASSERT_TRUE(extra);
      ASSERT_TRUE(server.removeChannel(*extra));
    }
  }  // each client disconnects without a close handshake
  run = false;
  for (auto& p : publishers) p.join();
  waitFor([&] { return server.clients() == 0; });
}

}  // namespace
