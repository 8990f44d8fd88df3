// The server half of CTest foxglove_ws_client (test/client_check.cmake): serves two channels on
// 127.0.0.1, an ephemeral port, and prints "port N" on stdout for the client
// (tests/node/foxglove_ws_check.mjs). When the client has subscribed to /ece/proto it publishes
// --messages messages on it, whose payloads and timestamps both sides compute with the same
// formulas; once the client has unsubscribed it publishes 5 more (which must not arrive) and then
// adds the channel /ece/done as the end marker; it exits when the client has gone.
//   foxglove_ws_serve_test [--messages N] [--wrong-timestamp]
// --wrong-timestamp sends message 3 one nanosecond late, to prove that the client check fails.
#include "common/foxglove_ws/server.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace {

using ece::foxglove_ws::ChannelId;

// Keep in step with tests/node/foxglove_ws_check.mjs.
std::vector<std::uint8_t> payload(int i) {
  std::vector<std::uint8_t> p(static_cast<std::size_t>((i * 37) % 300));  // message 0 is empty
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>((i * 7 + k * 13) & 0xff);
  return p;
}
std::uint64_t timestamp(int i) { return 1700000000123456789ULL + static_cast<std::uint64_t>(i) * 1000003ULL; }

std::vector<std::uint8_t> descriptorBytes() {  // every byte value: base64 must carry them all
  std::vector<std::uint8_t> b(256);
  for (int i = 0; i < 256; ++i) b[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(255 - i);
  return b;
}

bool waitFor(const std::function<bool()>& condition, const char* what) {
  for (int i = 0; i < 3000; ++i) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::cerr << "foxglove_ws_serve_test: timed out after 30 s waiting for " << what << "\n";
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  int messages = 50;
  bool wrong_timestamp = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--messages") && i + 1 < argc) {
      messages = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--wrong-timestamp")) {
      wrong_timestamp = true;
    } else {
      std::cerr << "usage: foxglove_ws_serve_test [--messages N] [--wrong-timestamp]\n";
      return 2;
    }
  }

  ece::foxglove_ws::Server server({.host = "127.0.0.1",
                                   .port = 0,
                                   .name = "ece foxglove_ws interop",
                                   .metadata = {{"check", "foxglove_ws"}},
                                   .log = [](const std::string& line) { std::cerr << "server: " << line << "\n"; }});
  auto proto = server.addChannel({.topic = "/ece/proto",
                                  .encoding = "protobuf",
                                  .schema_name = "ece.Test",
                                  .schema = descriptorBytes(),
                                  .schema_encoding = "protobuf"});
  const std::string idl = "module ece { struct Test { long x; }; };";
  auto text = server.addChannel({.topic = "/ece/idl",
                                 .encoding = "cdr",
                                 .schema_name = "ece::Test",
                                 .schema = {idl.begin(), idl.end()},
                                 .schema_encoding = "omgidl"});
  if (!proto || !text) {
    std::cerr << "foxglove_ws_serve_test: " << (!proto ? proto.error() : text.error()) << "\n";
    return 1;
  }
  if (auto s = server.start(); !s) {
    std::cerr << "foxglove_ws_serve_test: " << s.error() << "\n";
    return 1;
  }
  std::cout << "port " << server.port() << std::endl;

  if (!waitFor([&] { return server.hasSubscribers(*proto); }, "a subscription to /ece/proto")) return 1;
  for (int i = 0; i < messages; ++i) {
    server.publish(*proto, timestamp(i) + (wrong_timestamp && i == 3 ? 1 : 0), payload(i));
  }
  if (!waitFor([&] { return !server.hasSubscribers(*proto); }, "the client to unsubscribe")) return 1;
  for (int i = 0; i < 5; ++i) server.publish(*proto, timestamp(messages + i), payload(messages + i));
  if (auto done = server.addChannel({.topic = "/ece/done", .encoding = "json", .schema_encoding = "jsonschema"});
      !done) {
    std::cerr << "foxglove_ws_serve_test: " << done.error() << "\n";
    return 1;
  }
  if (!waitFor([&] { return server.clients() == 0; }, "the client to disconnect")) return 1;
  const auto stats = server.stats();
  server.stop();
  std::cerr << "foxglove_ws_serve_test: sent " << stats.messages_sent << ", dropped " << stats.messages_dropped << "\n";
  return 0;
}
