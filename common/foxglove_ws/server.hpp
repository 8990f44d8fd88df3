#pragma once
// A Foxglove WebSocket server (subprotocol foxglove.websocket.v1, foxglove/ws-protocol
// docs/spec.md): serves channels live to the Foxglove app, as foxglove_bridge does for ROS 2.
// The subset for viewing: serverInfo, advertise / unadvertise, status, subscribe /
// unsubscribe and binary messageData; no capabilities (README.md lists what is left out).
//
//   ece::foxglove_ws::Server server({.host = "127.0.0.1", .port = 8765, .name = "ece logger"});
//   ece::Status s = server.start();          // "cannot listen on 127.0.0.1:8765: Address already in use"
//   auto id = server.addChannel({.topic = "ece/graph", .encoding = "cdr",
//                                .schema_name = "ece::EceGraph", .schema = idl_bytes,
//                                .schema_encoding = "omgidl"});
//   if (!id) return ece::Status::fail(id.error());
//   server.publish(*id, log_time_ns, cdr.data(), cdr.size());   // any thread; cheap unsubscribed
//   server.stop();                           // or the destructor: closes clients, joins
//
// Decisions where the spec leaves room:
// - A client that does not offer foxglove.websocket.v1 is refused with HTTP 400 and a text
//   body saying so: the spec lets the connection continue only with a subprotocol both sides
//   speak, and a plain WebSocket client would not understand the messages anyway.
// - Client input the server cannot use (malformed JSON, an unknown or unsupported op, a bad
//   field, an unknown channel, a reused subscription id, a binary frame) is answered with a
//   status message naming the field and the problem; the connection stays open. Each entry
//   of a subscribe / unsubscribe list stands on its own: the good ones take effect.
// - Each client has a send queue bounded in bytes (ServerOptions::max_queue_bytes). A
//   message that would overflow it is dropped for that client only and counted; the client
//   gets one status warning (once per connection, so a client hovering at the limit is not
//   flooded with them; the count goes to the log when it disconnects). A message
//   larger than the whole bound still goes to a client whose queue is empty, so one big
//   message is never starved; memory per client is thus at most the bound plus one message.
//   serverInfo, advertise and unadvertise are never dropped (the client's view of the
//   channels must stay right); status replies to bad input are subject to the bound.
// - The payload of publish() is copied once and shared by all subscribed clients; only the
//   13-byte messageData header is per client.
// - schema bytes are base64-encoded for the binary schema encodings "protobuf" (a
//   FileDescriptorSet) and "flatbuffer" (a .bfbs), as Foxglove's docs ask; any other schema
//   encoding ("omgidl", "ros2msg", "ros2idl", "jsonschema", "") is sent as text and must be
//   UTF-8.
// - Channel ids start at 1 and are never reused within one Server.
#include "common/core/result.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ece::foxglove_ws {

using ChannelId = std::uint32_t;

// The subprotocol this server speaks.
inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

struct ChannelSpec {
  std::string topic{};                 // e.g. "ece/graph"; must not be empty
  std::string encoding{};              // message encoding: "cdr", "protobuf", "json", ...; not empty
  std::string schema_name{};           // e.g. "ece::EceGraph", "foxglove.SceneUpdate"
  std::vector<std::uint8_t> schema{};  // raw schema bytes (a FileDescriptorSet, IDL text, ...)
  std::string schema_encoding{};       // "protobuf", "omgidl", "ros2msg", "jsonschema", ...; "" omitted
};

struct ServerOptions {
  // An IP address. The default serves this host only; 0.0.0.0 serves every interface.
  std::string host = "127.0.0.1";
  std::uint16_t port = 8765;                            // 0: an ephemeral port (port() says which)
  std::string name = "ece";                             // serverInfo.name, which Foxglove shows
  std::size_t max_queue_bytes = std::size_t(64) << 20;  // per client; see the decisions above
  std::map<std::string, std::string> metadata{};        // serverInfo.metadata
  // Connects, disconnects, refused handshakes and client errors, one line each; called on the
  // server's thread. Empty: not reported.
  std::function<void(const std::string&)> log{};
};

struct ServerStats {
  std::size_t clients = 0;             // connected (handshake done)
  std::uint64_t messages_sent = 0;     // messageData frames written to a client
  std::uint64_t messages_dropped = 0;  // messageData frames dropped for a full queue
  std::size_t queued_bytes = 0;        // in all clients' send queues now
};

// Thread-safe: every member function may be called from any thread, concurrently (only not
// stop() or the destructor from inside ServerOptions::log, which runs on the thread they join).
class Server {
 public:
  explicit Server(ServerOptions options = {});
  ~Server();  // stop()
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds, listens and starts the server's thread. Fails (naming host:port and the reason)
  // when the address is not an IP address or cannot be bound, and when already started.
  Status start();
  // Closes every client (WebSocket close "going away"; a client that does not answer within
  // about a second is cut off), stops listening and joins the thread. Channels stay, so
  // start() may follow. Idempotent.
  void stop();
  // The port listened on; 0 when not started.
  std::uint16_t port() const;

  // Registers a channel and advertises it to every connected client. Channels may be added
  // before start(). Fails on an empty topic or encoding and on a text schema that is not UTF-8.
  Result<ChannelId> addChannel(const ChannelSpec& spec);
  // Unadvertises the channel to every client and ends its subscriptions.
  Status removeChannel(ChannelId id);

  // Sends one messageData frame (timestamp: log_time_ns) to every client subscribed to the
  // channel. Never blocks on a client; with no subscriber it neither copies nor allocates. An
  // unknown channel (e.g. just removed) is ignored.
  void publish(ChannelId channel, std::uint64_t log_time_ns, const std::uint8_t* data, std::size_t size);
  void publish(ChannelId channel, std::uint64_t log_time_ns, const std::vector<std::uint8_t>& data) {
    publish(channel, log_time_ns, data.data(), data.size());
  }
  // Whether any client is subscribed now, so that a caller can skip converting a message.
  bool hasSubscribers(ChannelId channel) const;

  std::size_t clients() const;
  ServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Standard base64 (RFC 4648, with padding): how binary schemas travel in advertise.
std::string base64Encode(const std::uint8_t* data, std::size_t size);

}  // namespace ece::foxglove_ws
