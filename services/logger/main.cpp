// logger: records every topic into one MCAP file per run (services/logger/README.md). A thin
// shell around ece_logger's Recorder: one raw reader per topic (the topic registry's, and
// those that discovery shows writers for), whose bytes go to the recorder unchanged.
//
//   ece_logger_fastdds [--config FILE] [--set key=value] [--domain N] [--log-level L]
//
// Config keys: config/logger.yaml (all optional; README.md "Configuration").
#include "common/bus/participant.hpp"
#include "common/bus/topics.hpp"
#include "common/core/paths.hpp"
#include "common/service/runner.hpp"
#include "services/logger/idl_schema.hpp"
#include "services/logger/logger_config.hpp"
#include "services/logger/recorder.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace bus = ece::bus;
namespace logger = ece::logger;
using ece::service::Context;
using ece::service::HealthLevel;

std::int64_t wallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string describe(const bus::Qos& q) {
  return std::string(q.reliability == bus::Reliability::kReliable ? "reliable" : "best_effort") +
         (q.durability == bus::Durability::kTransientLocal ? " transient_local" : " volatile") +
         (q.history == bus::History::kKeepAll ? " keep_all" : " keep_last " + std::to_string(q.depth));
}

std::string humanBytes(std::uint64_t b) {
  if (b < 1024) return std::to_string(b) + " B";
  char buf[32];
  if (b < 1024 * 1024) {
    std::snprintf(buf, sizeof buf, "%.1f KiB", static_cast<double>(b) / 1024.0);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / 1048576.0);
  }
  return buf;
}

// One reader per recorded topic; every sample goes to the recorder as it comes.
class Logger {
 public:
  Logger(Context& ctx, const logger::LoggerConfig& config, logger::Recorder& recorder)
      : ctx_(ctx), config_(config), recorder_(recorder) {}
  ~Logger() { stop(); }

  // The registry's topics, with the registry's reliability and durability (a stronger
  // reader would not match the writers, a weaker one could lose what they keep) and
  // KEEP_ALL history.
  void subscribeRegistry() {
    for (const bus::TopicSpec& spec : bus::topicRegistry()) {
      const std::string topic(spec.name);
      if (!logger::wanted(config_, topic)) continue;
      bus::Qos q = bus::qosFor(spec.qos);
      q.history = bus::History::kKeepAll;
      subscribe(topic, std::string(spec.type), q, bus::toString(spec.qos), false);
    }
  }

  // Topics that discovery shows writers for and that we do not read yet: read them with the
  // type the writers announce, as reliable and durable as every writer seen offers. Also
  // names (once per writer) a writer that our reader of its topic cannot match.
  void poll() {
    std::map<std::string, std::vector<bus::EndpointInfo>> writers;
    for (auto& e : ctx_.participant().discoveredEndpoints()) {
      if (!e.is_writer || e.topic.rfind("DCPS", 0) == 0 || !logger::wanted(config_, e.topic)) continue;
      writers[e.topic].push_back(std::move(e));
    }
    for (const auto& [topic, ws] : writers) {
      if (!readers_.count(topic) && !bus::findTopic(topic)) {
        bus::Qos q{bus::Reliability::kReliable, bus::Durability::kTransientLocal, bus::History::kKeepAll, 1};
        for (const auto& w : ws) {
          if (w.type != ws.front().type) continue;
          if (w.reliability == bus::Reliability::kBestEffort) q.reliability = bus::Reliability::kBestEffort;
          if (w.durability == bus::Durability::kVolatile) q.durability = bus::Durability::kVolatile;
        }
        subscribe(topic, ws.front().type, q, describe(q), true);
      }
      auto it = readers_.find(topic);
      if (it == readers_.end() || !it->second.reader) continue;
      for (const auto& w : ws) {
        if (!checked_.insert(w.guid).second) continue;
        std::string why;
        if (w.type != it->second.type) {
          why = "has type '" + w.type + "', the logger reads '" + it->second.type + "'";
        } else if (it->second.qos.reliability == bus::Reliability::kReliable &&
                   w.reliability == bus::Reliability::kBestEffort) {
          why = "is best effort, the logger's reader reliable";
        } else if (it->second.qos.durability == bus::Durability::kTransientLocal &&
                   w.durability == bus::Durability::kVolatile) {
          why = "is volatile, the logger's reader transient local";
        }
        if (!why.empty()) {
          ctx_.reportHealth(
              HealthLevel::kWarn, "input:" + topic,
              topic + ": writer " + w.guid + " (" + w.vendor + ") " + why + ": its samples are not recorded");
        }
      }
    }
  }

  // Stops every reader (no callback runs after this returns).
  void stop() {
    std::lock_guard lock(mutex_);
    for (auto& [topic, r] : readers_) r.reader.reset();
  }

  std::uint64_t dropped() const { return dropped_.load(); }

  // True when the recording has stopped on a disk error; reports it on ece/health once.
  bool reportFailure() {
    const std::string failure = recorder_.failure();
    if (failure.empty()) return false;
    if (!failure_reported_.exchange(true)) ctx_.reportError("recorder", failure);
    return true;
  }

 private:
  struct Reader {
    std::string type;
    bus::Qos qos;
    std::unique_ptr<bus::RawReader> reader;
  };

  void subscribe(const std::string& topic, const std::string& type, const bus::Qos& qos, const std::string& qos_name,
                 bool discovered) {
    std::lock_guard lock(mutex_);
    // Tried once: a topic the recorder or the vendor refuses is not tried again each poll.
    Reader& r = readers_[topic];
    r.type = type;
    r.qos = qos;
    if (ece::Status s = recorder_.addTopic({topic, type, qos_name, discovered}); !s) {
      report(topic, s);
      return;
    }
    try {
      r.reader = ctx_.participant().createReader(topic, type, qos, [this, topic, type](const bus::RawView& v) {
        const std::int64_t now = wallNs();
        if (!recorder_.recording()) {
          ++dropped_;
          return;
        }
        const ece::Status s = recorder_.write({topic, type, v.data, v.size, v.source_timestamp_ns, now});
        if (!s) report(topic, s);
      });
    } catch (const std::exception& e) {
      ctx_.reportError("input:" + topic, topic + ": cannot read it: " + e.what());
      return;
    }
    ctx_.log().info("recording {} ({}, {}{})", topic, type, qos_name, discovered ? ", discovered" : "");
  }

  void report(const std::string& topic, const ece::Status& s) {
    if (reportFailure()) return;
    ctx_.reportError("input:" + topic, s.error());
  }

  Context& ctx_;
  const logger::LoggerConfig& config_;
  logger::Recorder& recorder_;
  std::mutex mutex_;
  std::map<std::string, Reader> readers_;
  std::set<std::string> checked_;  // writer GUIDs already checked against our reader
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> failure_reported_{false};
};

}  // namespace

int main(int argc, char** argv) {
  ece::service::ServiceInfo info;
  info.process = "logger";
  info.default_config = ece::dataPath("config/logger/logger.yaml");
  info.known_keys = logger::loggerConfigKeys();
  return ece::service::run(info, argc, argv, [](Context& ctx) {
    const ece::Result<logger::LoggerConfig> config =
        logger::parseLoggerConfig(ctx.config().root(), ctx.config().source());
    if (!config) throw ece::Error(config.error());

    auto schemas = logger::IdlSchemas::fromDirectory(ece::dataPath("idl"));
    if (!schemas) {
      ctx.reportError("idl", schemas.error() + " (recording without schemas)");
    }
    std::shared_ptr<const logger::IdlSchemas> shared =
        schemas ? std::make_shared<const logger::IdlSchemas>(std::move(*schemas)) : nullptr;

    logger::RecorderOptions options = logger::toRecorderOptions(*config);
    options.domain = std::to_string(ctx.participant().domainId());
    logger::Recorder recorder(options, shared, [&ctx](const logger::FileEvent& e) {
      std::error_code ec;
      const std::string shown = std::filesystem::absolute(e.path, ec).string();
      if (e.kind == logger::FileEvent::kOpened) {
        ctx.log().info("writing {}", shown);
      } else {
        ctx.log().info("closed {} ({} messages; {})", shown, e.messages, e.reason);
      }
    });
    if (ece::Status s = recorder.start(wallNs()); !s) {
      ctx.reportError("recorder", s.error());
      return 1;
    }

    Logger log(ctx, *config, recorder);
    log.subscribeRegistry();
    const auto discover_every = std::chrono::duration<double>(config->discover_s);
    auto next_discovery = std::chrono::steady_clock::now();
    // Flush and rotation run here, every 50 ms; discovery every discover_s.
    while (!ctx.waitForShutdownFor(std::chrono::milliseconds(50))) {
      if (!recorder.tick(wallNs())) log.reportFailure();
      if (config->discover_s > 0 && std::chrono::steady_clock::now() >= next_discovery) {
        log.poll();
        next_discovery = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(discover_every);
      }
    }
    log.stop();
    const ece::Status closed = recorder.close();
    std::uint64_t total = 0;
    std::string silent;
    for (const auto& [topic, c] : recorder.counts()) {
      if (c.messages == 0) {
        silent += (silent.empty() ? "" : ", ") + topic;
        continue;
      }
      ctx.log().info("  {} ({}): {} messages, {}", topic, c.type, c.messages, humanBytes(c.bytes));
      total += c.messages;
    }
    if (!silent.empty()) ctx.log().info("  no messages on {}", silent);
    ctx.log().info("{} messages in {} file(s){}", total, recorder.files().size(),
                   log.dropped() > 0 ? ", " + std::to_string(log.dropped()) + " received after recording stopped" : "");
    if (!closed) {
      ctx.log().error("{}", closed.error());
      return 1;
    }
    return 0;
  });
}
