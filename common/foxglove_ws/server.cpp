#include "common/foxglove_ws/server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <limits>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <string_view>
#include <thread>
#include <utility>

namespace ece::foxglove_ws {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;

namespace {

constexpr std::uint8_t kMessageDataOpcode = 0x01;
constexpr std::size_t kMessageDataHeaderSize = 13;       // opcode, uint32 subscription id, uint64 timestamp
constexpr std::size_t kMaxClientMessage = 1 << 20;       // client ops are small JSON objects
constexpr auto kHttpTimeout = std::chrono::seconds(10);  // for the upgrade request and a refusal
constexpr auto kCloseGrace = std::chrono::seconds(1);    // stop(): how long a close handshake may take
constexpr auto kAcceptRetry = std::chrono::milliseconds(100);

enum class Level { kInfo = 0, kWarning = 1, kError = 2 };

// Never throws on bad UTF-8 (a message may quote client input).
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string statusJson(Level level, const std::string& message) {
  return dump(json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
}

// A JSON value as it may be quoted in an error message.
std::string quote(const json& j) {
  std::string s = dump(j);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

bool isBinarySchemaEncoding(const std::string& encoding) { return encoding == "protobuf" || encoding == "flatbuffer"; }

// `field` of a client message as a uint32 (ids are uint32 on the wire), or why it is not.
Result<std::uint32_t> readU32(const json& object, const char* field, const std::string& path) {
  auto it = object.find(field);
  if (it == object.end()) return Result<std::uint32_t>::fail(path + "." + field + ": missing");
  if (!it->is_number_unsigned() || it->get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max()) {
    return Result<std::uint32_t>::fail(path + "." + field + ": expected an unsigned 32-bit integer, got " + quote(*it));
  }
  return Result<std::uint32_t>::ok(static_cast<std::uint32_t>(it->get<std::uint64_t>()));
}

// Whether the upgrade request offers the subprotocol: Sec-WebSocket-Protocol is a comma
// separated list and may be split over several header lines.
bool offersSubprotocol(const http::request<http::string_body>& req) {
  auto range = req.equal_range(http::field::sec_websocket_protocol);
  for (auto it = range.first; it != range.second; ++it) {
    std::string_view list(it->value().data(), it->value().size());
    while (!list.empty()) {
      std::size_t comma = list.find(',');
      std::string_view token = list.substr(0, comma);
      while (!token.empty() && (token.front() == ' ' || token.front() == '\t')) token.remove_prefix(1);
      while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
      if (token == kSubprotocol) return true;
      list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
    }
  }
  return false;
}

std::string endpointText(const asio::ip::address& address, std::uint16_t port) {
  std::string host = address.to_string();
  return (address.is_v6() ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

// One WebSocket message to send. `body` is shared: an advertise goes to every client, a
// publish()ed payload to every subscriber; only a messageData header is per client.
struct Frame {
  bool binary = false;
  bool data = false;  // messageData (counted and droppable)
  std::array<std::uint8_t, kMessageDataHeaderSize> header{};
  std::size_t header_size = 0;
  std::shared_ptr<const std::string> body;
  std::size_t size() const { return header_size + body->size(); }
};

Frame textFrame(std::shared_ptr<const std::string> text) {
  Frame f;
  f.body = std::move(text);
  return f;
}

Frame textFrame(std::string text) { return textFrame(std::make_shared<const std::string>(std::move(text))); }

}  // namespace

class Session;

// Everything of a Server (Server::Impl), at namespace scope so that sessions can name it.
struct ServerState {
  explicit ServerState(ServerOptions o) : options(std::move(o)) {}

  struct Subscriber {
    std::shared_ptr<Session> session;
    std::uint32_t subscription_id = 0;
  };
  struct Channel {
    json advertised;  // the channel's entry of an advertise message
    std::vector<Subscriber> subscribers;
  };

  const ServerOptions options;

  // Channels, subscriptions and the open sessions. publish() and hasSubscribers() take it
  // shared; whatever changes them takes it exclusively. A session's own queue mutex is only
  // ever taken inside this one (never the other way round).
  mutable std::shared_mutex mutex;
  std::map<ChannelId, Channel> channels;
  ChannelId next_channel_id = 1;
  std::set<std::shared_ptr<Session>> open_sessions;

  // start() / stop() / port() state.
  mutable std::mutex lifecycle;
  std::unique_ptr<asio::io_context> ioc;
  std::unique_ptr<tcp::acceptor> acceptor;
  std::unique_ptr<asio::steady_timer> timer;  // accept retries, the close grace period
  std::thread thread;
  std::atomic<std::uint16_t> bound_port{0};
  std::string session_id;

  // Only touched on the server's thread.
  std::vector<std::shared_ptr<Session>> all_sessions;  // handshake or open, until finished
  bool stopping = false;

  std::atomic<std::uint64_t> messages_sent{0};
  std::atomic<std::uint64_t> messages_dropped{0};
  std::atomic<std::size_t> queued_bytes{0};

  void log(const std::string& line) const {
    if (options.log) options.log(line);
  }

  std::string serverInfoJson() const {
    json metadata = json::object();
    for (const auto& [k, v] : options.metadata) metadata[k] = v;
    // No capabilities, hence no supportedEncodings (the spec sets it only for client
    // publishing and services).
    return dump(json{{"op", "serverInfo"},
                     {"name", options.name},
                     {"capabilities", json::array()},
                     {"metadata", metadata},
                     {"sessionId", session_id}});
  }

  void doAccept();
  void openSession(const std::shared_ptr<Session>& s);
  void finishSession(const std::shared_ptr<Session>& s);
  void handleText(const std::shared_ptr<Session>& s, const std::string& text);
  void subscribe(const std::shared_ptr<Session>& s, const json& msg);
  void unsubscribe(const std::shared_ptr<Session>& s, const json& msg);
  void reply(const std::shared_ptr<Session>& s, Level level, const std::string& message);
};

struct Server::Impl : ServerState {
  using ServerState::ServerState;
};

// One client connection: the upgrade handshake, the read loop, the bounded send queue.
// All Beast calls happen on the server's thread; push() may come from any thread.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(ServerState& server, tcp::socket socket) : server_(server), ws_(std::move(socket)) {
    beast::error_code ec;
    auto remote = ws_.next_layer().socket().remote_endpoint(ec);
    peer_ = ec ? std::string("unknown peer") : endpointText(remote.address(), remote.port());
  }

  const std::string& peer() const { return peer_; }

  // Client subscriptions: subscription id -> channel. Guarded by ServerState::mutex.
  std::map<std::uint32_t, ChannelId> subscriptions;

  void run() {
    beast::get_lowest_layer(ws_).expires_after(kHttpTimeout);
    http::async_read(ws_.next_layer(), buffer_, request_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRequest(ec); });
  }

  // Queues a frame; false when it was dropped (queue full or connection closing). `bounded`
  // frames respect max_queue_bytes.
  bool push(Frame frame, bool bounded) {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (closed_) return false;
    const std::size_t size = frame.size();
    if (bounded && queue_bytes_ > 0 && queue_bytes_ + size > server_.options.max_queue_bytes) {
      if (frame.data) {
        server_.messages_dropped.fetch_add(1, std::memory_order_relaxed);
        // Once per connection: a client hovering at the limit would otherwise be told again and
        // again. The count goes to the log when it disconnects.
        if (dropped_++ == 0) {
          enqueueLocked(textFrame(statusJson(
              Level::kWarning, "send queue full (" + std::to_string(server_.options.max_queue_bytes) +
                                   " bytes): this client reads too slowly, so messages are dropped for it")));
        }
      }
      return false;
    }
    enqueueLocked(std::move(frame));
    return true;
  }

  // stop(): a WebSocket close "going away"; a session still in its handshake is cut off.
  void close() {
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      closed_ = true;
    }
    if (!open_) {
      forceClose();
      return;
    }
    ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {
      // The read loop ends with the peer's close frame (or an error) and finishes the session.
    });
  }

  void forceClose() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

 private:
  void enqueueLocked(Frame frame) {
    const std::size_t size = frame.size();
    queue_.push_back(std::move(frame));
    queue_bytes_ += size;
    server_.queued_bytes.fetch_add(size, std::memory_order_relaxed);
    if (!writing_ && open_) {
      writing_ = true;
      asio::post(ws_.get_executor(), [self = shared_from_this()] { self->writeNext(); });
    }
  }

  void onRequest(beast::error_code ec) {
    if (ec) {
      finish("no WebSocket upgrade request (" + ec.message() + ")", false);
      return;
    }
    if (!websocket::is_upgrade(request_)) {
      refuse("this is a Foxglove WebSocket server: connect with a WebSocket client offering the subprotocol " +
             std::string(kSubprotocol));
      return;
    }
    if (!offersSubprotocol(request_)) {
      const auto field = request_[http::field::sec_websocket_protocol];
      const std::string offered(field.data(), field.size());
      refuse("the client must offer the WebSocket subprotocol " + std::string(kSubprotocol) +
             " (Sec-WebSocket-Protocol); it offered " + (offered.empty() ? "none" : "'" + offered + "'"));
      return;
    }
    // Beast's own websocket timeouts from here on (they ping an idle client and drop a dead one).
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "ece_foxglove_ws");
    }));
    ws_.read_message_max(kMaxClientMessage);
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code e) { self->onAccept(e); });
  }

  // Answers a request that cannot become a foxglove.websocket.v1 connection with 400 and why.
  void refuse(const std::string& why) {
    server_.log("refused " + peer_ + ": " + why);
    auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request, request_.version());
    res->set(http::field::server, "ece_foxglove_ws");
    res->set(http::field::content_type, "text/plain; charset=utf-8");
    res->keep_alive(false);
    res->body() = why + "\n";
    res->prepare_payload();
    http::async_write(ws_.next_layer(), *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
      self->forceClose();
      self->finish("", false);
    });
  }

  void onAccept(beast::error_code ec) {
    if (ec) {
      finish("WebSocket handshake failed (" + ec.message() + ")", false);
      return;
    }
    if (server_.stopping) {
      forceClose();
      finish("", false);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      open_ = true;
    }
    server_.openSession(shared_from_this());
    server_.log("client " + peer_ + " connected");
    read();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
  }

  void onRead(beast::error_code ec) {
    if (ec) {
      finish(ec == websocket::error::closed ? "closed" : ec.message(), true);
      return;
    }
    if (ws_.got_text()) {
      std::string text = beast::buffers_to_string(buffer_.data());
      buffer_.consume(buffer_.size());
      server_.handleText(shared_from_this(), text);
    } else {
      std::uint8_t opcode = buffer_.size() > 0 ? static_cast<const std::uint8_t*>(buffer_.data().data())[0] : 0;
      buffer_.consume(buffer_.size());
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", opcode);
      server_.reply(shared_from_this(), Level::kError,
                    std::string("binary message (opcode ") + hex +
                        ") refused: this server announces no clientPublish or services capability, so a client may "
                        "send only JSON text messages");
    }
    read();
  }

  void writeNext() {
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      if (queue_.empty() || closed_) {
        writing_ = false;
        return;
      }
      current_ = std::move(queue_.front());
      queue_.pop_front();
    }
    inflight_ = current_.size();
    ws_.binary(current_.binary);
    buffers_ = {asio::const_buffer(current_.header.data(), current_.header_size),
                asio::const_buffer(current_.body->data(), current_.body->size())};
    ws_.async_write(buffers_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onWrite(ec); });
  }

  void onWrite(beast::error_code ec) {
    if (!ec && current_.data) server_.messages_sent.fetch_add(1, std::memory_order_relaxed);
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      queue_bytes_ -= inflight_;
    }
    server_.queued_bytes.fetch_sub(inflight_, std::memory_order_relaxed);
    inflight_ = 0;
    current_.body.reset();
    if (ec) {
      {
        std::lock_guard<std::mutex> lock(queue_mutex_);
        writing_ = false;
      }
      forceClose();  // the read loop fails next and finishes the session
      return;
    }
    writeNext();
  }

  // The session's end: out of the server's tables, its queue freed. Idempotent.
  void finish(const std::string& why, bool was_open) {
    if (finished_) return;
    finished_ = true;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      closed_ = true;
      server_.queued_bytes.fetch_sub(queue_bytes_ - inflight_, std::memory_order_relaxed);
      queue_bytes_ = inflight_;  // onWrite takes these off
      queue_.clear();
    }
    std::uint64_t dropped = 0;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      dropped = dropped_;
    }
    if (was_open) {
      server_.log("client " + peer_ + " disconnected (" + why +
                  (dropped ? "; " + std::to_string(dropped) + " messages dropped for it, it read too slowly)" : ")"));
    } else if (!why.empty())
      server_.log("client " + peer_ + ": " + why);
    server_.finishSession(shared_from_this());
  }

  ServerState& server_;
  websocket::stream<beast::tcp_stream> ws_;
  std::string peer_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  bool finished_ = false;  // server thread only

  std::mutex queue_mutex_;
  std::deque<Frame> queue_;
  std::size_t queue_bytes_ = 0;  // queued plus the one being written
  bool writing_ = false;         // a writeNext is posted or an async_write is in flight
  bool open_ = false;            // handshake done
  bool closed_ = false;          // no more frames
  std::uint64_t dropped_ = 0;    // messageData frames dropped for this client

  Frame current_;             // being written (server thread only)
  std::size_t inflight_ = 0;  // its size while an async_write is in flight
  std::array<asio::const_buffer, 2> buffers_;
};

// ---- ServerState (server thread unless noted) --------------------------------------------------

void ServerState::doAccept() {
  acceptor->async_accept(*ioc, [this](beast::error_code ec, tcp::socket socket) {
    if (stopping || ec == asio::error::operation_aborted) return;
    if (ec) {
      // E.g. out of file descriptors: retry shortly instead of spinning.
      log("accept failed: " + ec.message());
      timer->expires_after(kAcceptRetry);
      timer->async_wait([this](beast::error_code e) {
        if (!e && !stopping) doAccept();
      });
      return;
    }
    // Small frames (status, advertise, small messages) go out at once instead of waiting for
    // Nagle's algorithm to collect more.
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    auto session = std::make_shared<Session>(*this, std::move(socket));
    all_sessions.push_back(session);
    session->run();
    doAccept();
  });
}

void ServerState::openSession(const std::shared_ptr<Session>& s) {
  // Under the lock, so that a channel added meanwhile is advertised exactly once: either in
  // this first advertise or by addChannel to the open sessions.
  std::unique_lock<std::shared_mutex> lock(mutex);
  s->push(textFrame(serverInfoJson()), false);
  json list = json::array();
  for (const auto& [id, channel] : channels) list.push_back(channel.advertised);
  // The spec sends at least one advertise on connection, even without channels.
  s->push(textFrame(dump(json{{"op", "advertise"}, {"channels", std::move(list)}})), false);
  open_sessions.insert(s);
}

void ServerState::finishSession(const std::shared_ptr<Session>& s) {
  {
    std::unique_lock<std::shared_mutex> lock(mutex);
    for (const auto& [subscription, channel_id] : s->subscriptions) {
      auto it = channels.find(channel_id);
      if (it == channels.end()) continue;
      auto& subs = it->second.subscribers;
      std::erase_if(subs, [&](const Subscriber& sub) { return sub.session == s; });
    }
    s->subscriptions.clear();
    open_sessions.erase(s);
  }
  std::erase(all_sessions, s);
  if (stopping && all_sessions.empty()) timer->cancel();  // all closed before the grace period ended
}

void ServerState::reply(const std::shared_ptr<Session>& s, Level level, const std::string& message) {
  log("client " + s->peer() + ": " + message);
  s->push(textFrame(statusJson(level, message)), true);
}

void ServerState::handleText(const std::shared_ptr<Session>& s, const std::string& text) {
  json msg;
  try {
    msg = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    reply(s, Level::kError, "the message is not valid JSON: " + what);
    return;
  }
  if (!msg.is_object()) {
    reply(s, Level::kError, "the message is not a JSON object (expected {\"op\": ...}), got " + quote(msg));
    return;
  }
  auto op = msg.find("op");
  if (op == msg.end() || !op->is_string()) {
    reply(s, Level::kError,
          op == msg.end() ? std::string("op: missing (every message is a JSON object with a string field op)")
                          : "op: expected a string, got " + quote(*op));
    return;
  }
  const std::string& name = op->get_ref<const std::string&>();
  if (name == "subscribe") {
    subscribe(s, msg);
  } else if (name == "unsubscribe") {
    unsubscribe(s, msg);
  } else if (name == "advertise" || name == "unadvertise" || name == "getParameters" || name == "setParameters" ||
             name == "subscribeParameterUpdates" || name == "unsubscribeParameterUpdates" ||
             name == "subscribeConnectionGraph" || name == "unsubscribeConnectionGraph" || name == "fetchAsset") {
    reply(s, Level::kError,
          "op '" + name +
              "' is not supported: this server announces no capabilities (it serves subscribe and "
              "unsubscribe)");
  } else {
    reply(s, Level::kError, "op " + quote(*op) + " is unknown (this server serves subscribe and unsubscribe)");
  }
}

void ServerState::subscribe(const std::shared_ptr<Session>& s, const json& msg) {
  auto list = msg.find("subscriptions");
  if (list == msg.end() || !list->is_array()) {
    reply(s, Level::kError, "subscribe.subscriptions: expected an array of {id, channelId}");
    return;
  }
  std::vector<std::string> errors;
  {
    std::unique_lock<std::shared_mutex> lock(mutex);
    for (std::size_t i = 0; i < list->size(); ++i) {
      const json& entry = (*list)[i];
      const std::string path = "subscribe.subscriptions[" + std::to_string(i) + "]";
      if (!entry.is_object()) {
        errors.push_back(path + ": expected an object {id, channelId}, got " + quote(entry));
        continue;
      }
      auto id = readU32(entry, "id", path);
      auto channel_id = readU32(entry, "channelId", path);
      if (!id || !channel_id) {
        errors.push_back(!id ? id.error() : channel_id.error());
        continue;
      }
      if (auto used = s->subscriptions.find(*id); used != s->subscriptions.end()) {
        errors.push_back(path + ".id: subscription id " + std::to_string(*id) + " is already in use (on channel " +
                         std::to_string(used->second) + "); unsubscribe it first");
        continue;
      }
      auto channel = channels.find(*channel_id);
      if (channel == channels.end()) {
        errors.push_back(path + ".channelId: no channel " + std::to_string(*channel_id) + " is advertised");
        continue;
      }
      bool twice = false;
      for (const auto& sub : channel->second.subscribers) {
        if (sub.session == s) {
          errors.push_back(path + ".channelId: channel " + std::to_string(*channel_id) +
                           " is already subscribed as subscription " + std::to_string(sub.subscription_id) +
                           " (one subscription per channel)");
          twice = true;
        }
      }
      if (twice) continue;
      s->subscriptions[*id] = *channel_id;
      channel->second.subscribers.push_back({s, *id});
    }
  }
  for (const auto& e : errors) reply(s, Level::kError, e);
}

void ServerState::unsubscribe(const std::shared_ptr<Session>& s, const json& msg) {
  auto list = msg.find("subscriptionIds");
  if (list == msg.end() || !list->is_array()) {
    reply(s, Level::kError, "unsubscribe.subscriptionIds: expected an array of subscription ids");
    return;
  }
  std::vector<std::pair<Level, std::string>> problems;
  {
    std::unique_lock<std::shared_mutex> lock(mutex);
    for (std::size_t i = 0; i < list->size(); ++i) {
      const json& v = (*list)[i];
      const std::string path = "unsubscribe.subscriptionIds[" + std::to_string(i) + "]";
      if (!v.is_number_unsigned() || v.get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max()) {
        problems.emplace_back(Level::kError, path + ": expected an unsigned 32-bit integer, got " + quote(v));
        continue;
      }
      const auto id = static_cast<std::uint32_t>(v.get<std::uint64_t>());
      auto sub = s->subscriptions.find(id);
      if (sub == s->subscriptions.end()) {
        problems.emplace_back(Level::kWarning, path + ": no subscription " + std::to_string(id));
        continue;
      }
      if (auto channel = channels.find(sub->second); channel != channels.end()) {
        std::erase_if(channel->second.subscribers, [&](const Subscriber& x) { return x.session == s; });
      }
      s->subscriptions.erase(sub);
    }
  }
  for (const auto& [level, text] : problems) reply(s, level, text);
}

// ---- Server ------------------------------------------------------------------------------------

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Server::~Server() { stop(); }

Status Server::start() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.lifecycle);
  const std::string where = m.options.host + ":" + std::to_string(m.options.port);
  if (m.thread.joinable()) return Status::fail("cannot listen on " + where + ": the server is already started");
  beast::error_code ec;
  const auto address = asio::ip::make_address(m.options.host, ec);
  if (ec) return Status::fail("cannot listen on " + where + ": host is not an IP address (e.g. 127.0.0.1, 0.0.0.0)");
  const tcp::endpoint endpoint(address, m.options.port);
  const std::string at = "cannot listen on " + endpointText(address, m.options.port) + ": ";

  auto ioc = std::make_unique<asio::io_context>(1);
  auto acceptor = std::make_unique<tcp::acceptor>(*ioc);
  if (acceptor->open(endpoint.protocol(), ec); ec) return Status::fail(at + ec.message());
  // SO_REUSEADDR: a restart may bind while old connections linger in TIME_WAIT; Linux still
  // refuses a port that another socket listens on.
  if (acceptor->set_option(asio::socket_base::reuse_address(true), ec); ec) return Status::fail(at + ec.message());
  if (acceptor->bind(endpoint, ec); ec) return Status::fail(at + ec.message());
  if (acceptor->listen(asio::socket_base::max_listen_connections, ec); ec) return Status::fail(at + ec.message());
  const auto local = acceptor->local_endpoint(ec);
  if (ec) return Status::fail(at + ec.message());

  m.ioc = std::move(ioc);
  m.acceptor = std::move(acceptor);
  m.timer = std::make_unique<asio::steady_timer>(*m.ioc);
  m.stopping = false;
  m.session_id = std::to_string(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
  m.bound_port = local.port();
  m.doAccept();
  m.thread = std::thread([&m] {
    for (;;) {
      try {
        m.ioc->run();
        return;
      } catch (const std::exception& e) {
        m.log(std::string("internal error (the server goes on): ") + e.what());
      }
    }
  });
  return Status::ok();
}

void Server::stop() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.lifecycle);
  if (!m.thread.joinable()) return;
  asio::post(*m.ioc, [&m] {
    m.stopping = true;
    beast::error_code ignored;
    m.acceptor->close(ignored);
    m.timer->cancel();
    const auto sessions = m.all_sessions;  // close() may finish sessions
    for (const auto& s : sessions) s->close();
    if (m.all_sessions.empty()) return;
    m.timer->expires_after(kCloseGrace);
    m.timer->async_wait([&m](beast::error_code ec) {
      if (ec) return;
      const auto left = m.all_sessions;
      for (const auto& s : left) s->forceClose();
    });
  });
  m.thread.join();
  {
    std::unique_lock<std::shared_mutex> tables(m.mutex);
    for (auto& [id, channel] : m.channels) channel.subscribers.clear();
    for (const auto& s : m.open_sessions) s->subscriptions.clear();
    m.open_sessions.clear();
  }
  m.all_sessions.clear();
  m.timer.reset();
  m.acceptor.reset();
  m.ioc.reset();  // destroys handlers posted by publish() after the thread ended
  m.bound_port = 0;
}

std::uint16_t Server::port() const { return impl_->bound_port; }

Result<ChannelId> Server::addChannel(const ChannelSpec& spec) {
  const std::string what = "addChannel('" + spec.topic + "')";
  if (spec.topic.empty()) return Result<ChannelId>::fail("addChannel: topic is empty");
  if (spec.encoding.empty()) return Result<ChannelId>::fail(what + ": encoding is empty (e.g. cdr, protobuf, json)");
  json entry{{"topic", spec.topic}, {"encoding", spec.encoding}, {"schemaName", spec.schema_name}};
  if (isBinarySchemaEncoding(spec.schema_encoding)) {
    entry["schema"] = base64Encode(spec.schema.data(), spec.schema.size());
  } else {
    entry["schema"] = std::string(spec.schema.begin(), spec.schema.end());
  }
  if (!spec.schema_encoding.empty()) entry["schemaEncoding"] = spec.schema_encoding;
  try {
    (void)entry.dump();  // strict: throws on a string that is not UTF-8
  } catch (const json::type_error&) {
    return Result<ChannelId>::fail(what + ": topic, encoding, schema_name and schema_encoding must be UTF-8, and so " +
                                   "must a schema sent as text (schema_encoding '" + spec.schema_encoding +
                                   "'; only protobuf and flatbuffer schemas are binary)");
  }
  Impl& m = *impl_;
  std::unique_lock<std::shared_mutex> lock(m.mutex);
  if (m.next_channel_id == 0) return Result<ChannelId>::fail(what + ": out of channel ids");
  const ChannelId id = m.next_channel_id++;
  entry["id"] = id;
  auto advertise =
      std::make_shared<const std::string>(dump(json{{"op", "advertise"}, {"channels", json::array({entry})}}));
  m.channels[id] = ServerState::Channel{std::move(entry), {}};
  for (const auto& s : m.open_sessions) s->push(textFrame(advertise), false);
  return Result<ChannelId>::ok(id);
}

Status Server::removeChannel(ChannelId id) {
  Impl& m = *impl_;
  std::unique_lock<std::shared_mutex> lock(m.mutex);
  auto it = m.channels.find(id);
  if (it == m.channels.end()) return Status::fail("removeChannel: no channel " + std::to_string(id));
  for (const auto& sub : it->second.subscribers) sub.session->subscriptions.erase(sub.subscription_id);
  m.channels.erase(it);
  auto unadvertise =
      std::make_shared<const std::string>(dump(json{{"op", "unadvertise"}, {"channelIds", json::array({id})}}));
  for (const auto& s : m.open_sessions) s->push(textFrame(unadvertise), false);
  return Status::ok();
}

void Server::publish(ChannelId channel, std::uint64_t log_time_ns, const std::uint8_t* data, std::size_t size) {
  Impl& m = *impl_;
  std::shared_lock<std::shared_mutex> lock(m.mutex);
  auto it = m.channels.find(channel);
  if (it == m.channels.end() || it->second.subscribers.empty()) return;
  auto body = size == 0 ? std::make_shared<const std::string>()
                        : std::make_shared<const std::string>(reinterpret_cast<const char*>(data), size);
  for (const auto& sub : it->second.subscribers) {
    Frame f;
    f.binary = true;
    f.data = true;
    f.header_size = kMessageDataHeaderSize;
    f.header[0] = kMessageDataOpcode;
    for (int i = 0; i < 4; ++i) f.header[1 + i] = static_cast<std::uint8_t>(sub.subscription_id >> (8 * i));
    for (int i = 0; i < 8; ++i) f.header[5 + i] = static_cast<std::uint8_t>(log_time_ns >> (8 * i));
    f.body = body;
    sub.session->push(std::move(f), true);
  }
}

bool Server::hasSubscribers(ChannelId channel) const {
  std::shared_lock<std::shared_mutex> lock(impl_->mutex);
  auto it = impl_->channels.find(channel);
  return it != impl_->channels.end() && !it->second.subscribers.empty();
}

std::size_t Server::clients() const {
  std::shared_lock<std::shared_mutex> lock(impl_->mutex);
  return impl_->open_sessions.size();
}

ServerStats Server::stats() const {
  ServerStats s;
  s.clients = clients();
  s.messages_sent = impl_->messages_sent.load(std::memory_order_relaxed);
  s.messages_dropped = impl_->messages_dropped.load(std::memory_order_relaxed);
  s.queued_bytes = impl_->queued_bytes.load(std::memory_order_relaxed);
  return s;
}

std::string base64Encode(const std::uint8_t* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= size; i += 3) {
    const std::uint32_t v = (std::uint32_t(data[i]) << 16) | (std::uint32_t(data[i + 1]) << 8) | data[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (const std::size_t rest = size - i; rest > 0) {
    std::uint32_t v = std::uint32_t(data[i]) << 16;
    if (rest == 2) v |= std::uint32_t(data[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace ece::foxglove_ws
