#include "common/service/runner.hpp"

#include "common/bus/bus.hpp"

#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <condition_variable>
#include <iostream>
#include <mutex>
#include <thread>

namespace ece::service {

namespace {

class ContextImpl final : public Context {
 public:
  ContextImpl(std::string process, Config config, std::shared_ptr<bus::Participant> participant,
              std::shared_ptr<spdlog::logger> log)
      : process_(std::move(process)),
        instance_(bus::uniqueClientId(process_)),
        config_(std::move(config)),
        participant_(std::move(participant)),
        log_(std::move(log)),
        heartbeat_(*participant_, bus::topics::kHeartbeat),
        health_(*participant_, bus::topics::kHealth) {}

  const Config& config() const override { return config_; }
  bus::Participant& participant() override { return *participant_; }
  spdlog::logger& log() override { return *log_; }
  const std::string& process() const override { return process_; }
  const std::string& instance() const override { return instance_; }

  void reportHealth(HealthLevel level, const std::string& source, const std::string& message) override {
    std::lock_guard lock(health_mutex_);
    if (throttle_.admit({level, source, message}, HealthThrottle::Clock::now())) {
      publishHealth({level, source, message});
    } else {
      log_->debug("health source={} message=\"{}\" (rate-limited)", source, message);
    }
  }
  // Summaries of rate-limited sources whose window ended (all of them at shutdown).
  void flushHealth(HealthThrottle::Clock::time_point now) {
    std::lock_guard lock(health_mutex_);
    for (const HealthReport& r : throttle_.due(now)) publishHealth(r);
  }

  void waitForShutdown() override {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return stop_.load(); });
  }
  bool waitForShutdownFor(std::chrono::milliseconds d) override {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, d, [&] { return stop_.load(); });
  }
  bool shutdownRequested() const override { return stop_.load(); }
  void requestShutdown() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
  }

  // 1 Hz heartbeat; health summaries are flushed every 100 ms.
  void heartbeatLoop() {
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t seq = 0;
    int tick = 0;
    do {
      flushHealth(HealthThrottle::Clock::now());
      if (tick++ % 10 != 0) continue;
      ece::msg::Heartbeat hb;
      hb.header().stamp(bus::timeNow());
      hb.process(process_);
      hb.instance(instance_);
      hb.vendor(participant_->vendor());
      hb.version(ECE_VERSION);
      hb.sequence_number(++seq);
      hb.uptime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      heartbeat_.publish(hb);
    } while (!waitForShutdownFor(std::chrono::milliseconds(100)));
    flushHealth(HealthThrottle::Clock::time_point::max());
  }

 private:
  // Caller holds health_mutex_.
  void publishHealth(const HealthReport& r) {
    const auto lvl = r.level == HealthLevel::kError  ? spdlog::level::err
                     : r.level == HealthLevel::kWarn ? spdlog::level::warn
                                                     : spdlog::level::info;
    log_->log(lvl, "health source={} message=\"{}\"", r.source, r.message);
    ece::msg::Health h;
    h.header().stamp(bus::timeNow());
    h.process(process_);
    h.instance(instance_);
    h.level(r.level == HealthLevel::kError  ? ece::msg::HEALTH_ERROR
            : r.level == HealthLevel::kWarn ? ece::msg::HEALTH_WARN
                                            : ece::msg::HEALTH_OK);
    h.source(r.source);
    h.message(r.message);
    health_.publish(h);
  }

  std::string process_;
  std::string instance_;
  Config config_;
  std::shared_ptr<bus::Participant> participant_;
  std::shared_ptr<spdlog::logger> log_;
  bus::Publisher<ece::msg::Heartbeat> heartbeat_;
  std::mutex health_mutex_;
  HealthThrottle throttle_;
  bus::Publisher<ece::msg::Health> health_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<bool> stop_{false};
};

}  // namespace

int run(const ServiceInfo& info, int argc, char** argv, const Body& body) {
  // Block the shutdown signals in every thread (DDS threads inherit the mask); one thread
  // waits for them and turns them into requestShutdown().
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  CLI::App app{"ECE " + info.process};
  std::string config_path = info.default_config;
  std::vector<std::string> overrides;
  int domain = -1;
  std::string log_level = "info";
  std::string dds_profile;
  app.add_option("--config", config_path, "YAML configuration file");
  app.add_option("--set", overrides, "override a config key: key.path=value (repeatable)");
  app.add_option("--domain", domain, "DDS domain id (default: $ECE_DOMAIN_ID, $ROS_DOMAIN_ID, 0)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--dds-profile", dds_profile, "vendor DDS profile file (default: deploy/dds/$ECE_DDS_PROFILE)");
  if (info.add_flags) info.add_flags(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  auto log = spdlog::stderr_color_mt(info.process);
  log->set_pattern("%Y-%m-%dT%H:%M:%S.%e %n %^%l%$ %v");
  log->set_level(spdlog::level::from_str(log_level));
  log->flush_on(spdlog::level::warn);

  Config config;
  try {
    if (!config_path.empty()) config = Config::fromFile(config_path);
    for (const auto& o : overrides) config.applyOverride(o);
    if (!info.known_keys.empty()) config.rejectUnknown(info.known_keys);
  } catch (const ece::Error& e) {
    log->error("bad configuration: {}", e.what());
    log->flush();
    return 2;
  }

  std::shared_ptr<bus::Participant> participant;
  try {
    bus::ParticipantOptions opts;
    opts.domain_id = domain;
    opts.name = info.process;
    opts.profile_file = dds_profile;
    participant = bus::createParticipant(opts);
  } catch (const std::invalid_argument& e) {
    log->error("bad configuration: {}", e.what());
    log->flush();
    return 2;
  } catch (const std::exception& e) {
    log->error("cannot start: {}", e.what());
    log->flush();
    return 1;
  }

  int rc = 0;
  {
    ContextImpl ctx(info.process, std::move(config), participant, log);
    log->info("started vendor={} domain={} instance={} config={}", participant->vendor(), participant->domainId(),
              ctx.instance(), config_path.empty() ? "<defaults>" : config_path);
    std::atomic<bool> done{false};
    std::thread signal_thread([&] {
      const timespec tick{0, 100 * 1000 * 1000};
      while (!done) {
        const int sig = sigtimedwait(&signals, nullptr, &tick);
        if (sig == SIGINT || sig == SIGTERM) {
          log->info("signal {} received, shutting down", sig);
          ctx.requestShutdown();
        }
      }
    });
    std::thread heartbeat_thread([&] { ctx.heartbeatLoop(); });
    try {
      rc = body(ctx);
    } catch (const ece::Error& e) {
      log->error("bad configuration: {}", e.what());
      rc = 2;
    } catch (const std::exception& e) {
      log->error("fatal: {}", e.what());
      rc = 1;
    }
    ctx.requestShutdown();
    heartbeat_thread.join();
    done = true;
    signal_thread.join();
    log->info("stopped rc={}", rc);
  }
  participant.reset();
  log->flush();
  spdlog::drop(info.process);
  return rc;
}

}  // namespace ece::service
