#pragma once
// Helpers for service integration tests built with ece_service_test (cmake/EceHelpers.cmake),
// which defines ECE_SERVICE_BIN (the service binary under test) and ECE_CLIENT_VENDOR.
#include "common/bus/bus.hpp"
#include "tests/support/child_process.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ece::test {

// An empty folder of its own under gtest's temp dir, per service, client vendor and name.
inline std::string freshTempDir(const std::string& service, const std::string& name) {
  const auto dir = std::filesystem::path(testing::TempDir()) / (service + "_" + ECE_CLIENT_VENDOR + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Starts ECE_SERVICE_BIN on `domain` with extra flags; its output goes to a log file that
// ChildProcess::output() returns for failure messages.
inline std::unique_ptr<ChildProcess> startService(const std::string& service, int domain, const std::string& name,
                                                  std::vector<std::string> args = {}) {
  args.insert(args.begin(), {"--domain", std::to_string(domain)});
  auto p = std::make_unique<ChildProcess>(ECE_SERVICE_BIN, args, std::vector<std::string>{},
                                          freshTempDir(service, name + "_log") + "/service.log");
  EXPECT_TRUE(p->started());
  return p;
}

// True once `client` gets any reply to `ping` (20 tries of 500 ms). Matched both ways is not
// yet "replies reach us": the server's reply writer may match our reader a moment later.
template <class Req, class Rep>
bool answersPing(ece::bus::Client<Req, Rep>& client, const Req& ping) {
  bool answered = false;
  for (int i = 0; i < 20 && !answered; ++i) answered = client.call(ping, std::chrono::milliseconds(500)).has_value();
  return answered;
}

// The next Health message from `source` whose text contains `needle`, within `timeout`.
inline std::optional<ece::msg::Health> waitHealth(ece::bus::Subscriber<ece::msg::Health>& health,
                                                  const std::string& source, const std::string& needle,
                                                  std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    auto h = health.takeFor(std::chrono::milliseconds(100));
    if (h && h->source() == source && h->message().find(needle) != std::string::npos) return h;
  }
  return std::nullopt;
}

// The service's heartbeat (within 5 s) names `process` and the service's vendor, which is
// not the client's: the test really crosses vendors.
inline void expectHeartbeatFromOtherVendor(ece::bus::Subscriber<ece::msg::Heartbeat>& heartbeats,
                                           const std::string& process, const std::string& client_vendor) {
  std::optional<ece::msg::Heartbeat> hb;
  for (int i = 0; i < 50 && !(hb && hb->process() == process); ++i)
    hb = heartbeats.takeFor(std::chrono::milliseconds(100));
  ASSERT_TRUE(hb && hb->process() == process);
  EXPECT_EQ(hb->vendor(), ECE_SERVICE_VENDOR);
  EXPECT_NE(hb->vendor(), client_vendor);
}

}  // namespace ece::test
