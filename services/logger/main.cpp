// logger: records every topic into one MCAP file per run (services/logger/README.md). A thin
// shell around ece_logger's Recorder: one raw reader per topic (the topic registry's, and
// those that discovery shows writers for), whose bytes go to the recorder unchanged, and
// the Foxglove views of a few of them (views.hpp) beside them; the same channels go live to
// Foxglove over a WebSocket (common/foxglove_ws) when live_port is set.
//
//   ece_logger_fastdds [--config FILE] [--set key=value] [--domain N] [--log-level L]
//
// Config keys: config/logger.yaml (all optional; README.md "Configuration").
#include "common/bus/participant.hpp"
#include "common/bus/topics.hpp"
#include "common/core/paths.hpp"
#include "common/foxglove_ws/server.hpp"
#include "common/service/runner.hpp"
#include "services/logger/idl_schema.hpp"
#include "services/logger/logger_config.hpp"
#include "services/logger/recorder.hpp"
#include "services/logger/views.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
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
  // `views` (views: false), `schemas` (no IDL) and `live` (live_port: 0) may be null.
  Logger(Context& ctx, const logger::LoggerConfig& config, logger::Recorder& recorder, const logger::ViewMaker* views,
         const logger::IdlSchemas* schemas, ece::foxglove_ws::Server* live)
      : ctx_(ctx), config_(config), recorder_(recorder), views_(views), schemas_(schemas), live_(live) {
    if (live_ && views_) {
      for (const logger::ViewChannel& c : views_->channels()) {
        auto id = live_->addChannel({c.topic, "protobuf", c.schema_name, c.schema, "protobuf"});
        if (id) {
          live_views_[c.topic] = *id;
        } else {
          ctx_.reportError("live", c.topic + ": " + id.error());
        }
      }
    }
  }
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

  // At a stop: goes on recording while the logger is behind -- the last sample arrived more
  // than 0.2 s after its source time, and samples still arrive -- for at most max_s, so that
  // what reliable writers still hold for it is not lost. Returns how far behind it stopped
  // (0 when it caught up).
  double drain(double max_s) {
    constexpr std::int64_t kCaughtUp = 200'000'000;
    const std::int64_t end = wallNs() + static_cast<std::int64_t>(max_s * 1e9);
    while (wallNs() < end && recorder_.recording()) {
      if (last_lag_ns_.load() < kCaughtUp || wallNs() - last_arrival_ns_.load() > kCaughtUp) return 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return static_cast<double>(std::max<std::int64_t>(last_lag_ns_.load(), 0)) * 1e-9;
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
    const std::optional<ece::foxglove_ws::ChannelId> live = advertise(topic, type);
    const bool viewed = views_ && views_->hasView(topic);
    try {
      r.reader =
          ctx_.participant().createReader(topic, type, qos, [this, topic, type, live, viewed](const bus::RawView& v) {
            const std::int64_t now = wallNs();
            last_lag_ns_ = v.source_timestamp_ns > 0 ? now - v.source_timestamp_ns : 0;
            last_arrival_ns_ = now;
            if (live && live_->hasSubscribers(*live))
              live_->publish(*live, static_cast<std::uint64_t>(now), v.data, v.size);
            if (!recorder_.recording()) {
              ++dropped_;
              return;
            }
            const ece::Status s = recorder_.write({topic, type, v.data, v.size, v.source_timestamp_ns, now},
                                                  {v.writer_guid, v.vendor, v.sequence_number});
            if (!s) report(topic, s);
            if (viewed) writeViews(topic, type, v, now);
          });
    } catch (const std::exception& e) {
      ctx_.reportError("input:" + topic, topic + ": cannot read it: " + e.what());
      return;
    }
    ctx_.log().info("recording {} ({}, {}{})", topic, type, qos_name, discovered ? ", discovered" : "");
  }

  void writeViews(const std::string& topic, const std::string& type, const bus::RawView& v, std::int64_t now) {
    auto views = views_->make(topic, type, v.data, v.size, now);
    if (!views) {
      ctx_.reportHealth(HealthLevel::kWarn, "view:" + topic, views.error() + " (recorded, not drawn)");
      return;
    }
    for (const logger::View& view : *views) {
      const auto* data = reinterpret_cast<const std::uint8_t*>(view.data.data());
      if (ece::Status s = recorder_.write({view.topic, view.type, data, view.data.size(), 0, now}); !s) {
        report(view.topic, s);
      }
      if (auto it = live_views_.find(view.topic); it != live_views_.end())
        live_->publish(it->second, static_cast<std::uint64_t>(now), data, view.data.size());
    }
  }

  // A live channel for a DDS topic: its CDR with the type's omgidl schema, as in the file. A
  // type without a schema is not served (Foxglove could not decode it).
  std::optional<ece::foxglove_ws::ChannelId> advertise(const std::string& topic, const std::string& type) {
    if (!live_) return std::nullopt;
    const std::optional<std::string> text = schemas_ ? schemas_->schemaText(type) : std::nullopt;
    if (!text) {
      ctx_.log().info("live: {} not served ({}: no omgidl schema)", topic, type);
      return std::nullopt;
    }
    auto id = live_->addChannel({topic, "cdr", type, std::vector<std::uint8_t>(text->begin(), text->end()), "omgidl"});
    if (!id) {
      ctx_.reportError("live", topic + ": " + id.error());
      return std::nullopt;
    }
    return *id;
  }

  void report(const std::string& topic, const ece::Status& s) {
    if (reportFailure()) return;
    ctx_.reportError("input:" + topic, s.error());
  }

  Context& ctx_;
  const logger::LoggerConfig& config_;
  logger::Recorder& recorder_;
  const logger::ViewMaker* views_;
  const logger::IdlSchemas* schemas_;
  ece::foxglove_ws::Server* live_;
  std::map<std::string, ece::foxglove_ws::ChannelId> live_views_;  // view topic -> channel (set once)
  std::mutex mutex_;
  std::map<std::string, Reader> readers_;
  std::set<std::string> checked_;  // writer GUIDs already checked against our reader
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::int64_t> last_lag_ns_{0};  // arrival - source time of the last sample
  std::atomic<std::int64_t> last_arrival_ns_{0};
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

    std::optional<logger::ViewMaker> views;
    if (config->views) {
      logger::ViewOptions vo;
      vo.frames = config->frames;
      if (config->has_robot) {
        auto robot = ece::robot::loadRobotSetup(ctx.config().root()["robot"], ctx.config().directory());
        if (!robot) throw ece::Error(ctx.config().source() + ": " + robot.error());
        vo.robot = std::move(*robot);
      }
      ctx.log().info("views: {}", vo.robot ? "robot " + vo.robot->model.name() + ", " +
                                                 std::to_string(vo.frames.size()) + " sensor frame(s)"
                                           : "no robot: no frames, beliefs or policies drawn");
      views.emplace(std::move(vo));
      for (const logger::ViewChannel& c : views->channels()) {
        if (ece::Status s = recorder.addTopic(c.topicInfo(), c.schema); !s) ctx.reportError("recorder", s.error());
      }
    }

    // The live view: failing to listen (the port taken) leaves the recording as it is.
    std::optional<ece::foxglove_ws::Server> live;
    if (config->live_port > 0) {
      ece::foxglove_ws::ServerOptions lo;
      lo.host = config->live_host;
      lo.port = static_cast<std::uint16_t>(config->live_port);
      lo.name = "ece logger (" + std::string(ctx.participant().vendor()) + ", domain " + options.domain + ")";
      lo.max_queue_bytes = static_cast<std::size_t>(config->live_queue_mb * 1048576.0);
      lo.log = [&ctx](const std::string& line) { ctx.log().info("live: {}", line); };
      live.emplace(lo);
      if (ece::Status s = live->start(); !s) {
        ctx.reportHealth(HealthLevel::kWarn, "live", s.error() + ": no live view (the recording goes on)");
        live.reset();
      } else {
        ctx.log().info("live view for Foxglove on ws://{}:{}", config->live_host, live->port());
      }
    }

    Logger log(ctx, *config, recorder, views ? &*views : nullptr, shared.get(), live ? &*live : nullptr);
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
    if (const double behind = log.drain(config->stop_drain_s); behind > 0) {
      ctx.log().warn(
          "stopped {:.1f} s behind the writers after waiting stop_drain_s = {} s: what they still held "
          "for the logger is not recorded",
          behind, config->stop_drain_s);
    }
    log.stop();
    if (live) live->stop();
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
