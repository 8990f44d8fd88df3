#pragma once
// The skeleton every ECE process shares:
//
//   int main(int argc, char** argv) {
//     return ece::service::run({.process = "perception", .default_config = "..."}, argc, argv,
//                              [](ece::service::Context& ctx) {
//       ... create publishers/subscribers from ctx.participant(), read ctx.config() ...
//       ctx.waitForShutdown();
//       return 0;
//     });
//   }
//
// run() parses the flags (--config FILE, --set key=value..., --domain N, --log-level L,
// --dds-profile FILE), loads the YAML config, creates the DDS participant, publishes a 1 Hz
// Heartbeat and Health changes, turns SIGINT/SIGTERM into a clean shutdown (the body
// returns, threads are joined, logs flushed) and exits non-zero with a clear message on a
// bad configuration.

#include "common/bus/participant.hpp"
#include "common/service/config.hpp"
#include "common/service/health_throttle.hpp"

#include <spdlog/logger.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>

namespace CLI {
class App;
}

namespace ece::service {

class Context {
 public:
  virtual ~Context() = default;
  virtual const Config& config() const = 0;
  virtual bus::Participant& participant() = 0;
  virtual spdlog::logger& log() = 0;
  virtual const std::string& process() const = 0;
  virtual const std::string& instance() const = 0;
  // Logs and publishes on ece/health. `source` names the part ("input:ece/points", "config").
  // Rate-limited per source (HealthThrottle: 5 per second, then one summary per second).
  virtual void reportHealth(HealthLevel level, const std::string& source, const std::string& message) = 0;
  void reportError(const std::string& source, const std::string& message) {
    reportHealth(HealthLevel::kError, source, message);
  }
  // Blocks until SIGINT/SIGTERM (or requestShutdown()).
  virtual void waitForShutdown() = 0;
  // Waits up to `d`; true when shutdown was requested.
  virtual bool waitForShutdownFor(std::chrono::milliseconds d) = 0;
  virtual bool shutdownRequested() const = 0;
  virtual void requestShutdown() = 0;
};

struct ServiceInfo {
  std::string process;         // e.g. "perception"
  std::string default_config;  // path used when --config is not given ("" = no file)
  // Keys the service understands (dotted); anything else in the file is an error.
  std::vector<std::string> known_keys;
  // Extra flags of the service (optional).
  std::function<void(CLI::App&)> add_flags;
};

using Body = std::function<int(Context&)>;

// Returns the process exit code: the body's, 2 for bad flags/config, 1 for a failure to
// start (e.g. no DDS participant).
int run(const ServiceInfo& info, int argc, char** argv, const Body& body);

}  // namespace ece::service
