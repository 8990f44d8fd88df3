// contingency_executor: ExecuteRequest (ece/execute/request) -> runs the approach policy and
// the hybrid automaton on the robot (README "Robot interface") -> ExecuteResult
// (ece/execute/reply), with ExecutionEvents on ece/execution_events. A thin shell around
// ece_contingency_executor: requests are decoded by wire.hpp, checked by Executor::check,
// never trusted.
//
//   ece_contingency_executor_fastdds [--config FILE] [--set key=value] [--domain N]
//
// Config keys: README.md "Configuration" (robot.*, control_rate_hz, sensor_timeout_s, ...).
//
// One run at a time. The bus Server runs a request's whole execution on its thread (a run
// takes seconds to a minute); a request that arrives meanwhile is refused at once by a
// second reader of the request topic ("busy: ..."), so no stale plan waits in a queue to
// move the robot after the scene has changed.
#include "common/bus/bus.hpp"
#include "common/core/paths.hpp"
#include "common/service/runner.hpp"
#include "robot_link.hpp"
#include "services/contingency_executor/executor.hpp"
#include "services/contingency_executor/wire.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace ex = ece::executor;
using ece::service::Context;
using ece::service::HealthLevel;
using Key = std::pair<std::string, std::uint64_t>;

const std::vector<std::string> kKnownKeys = {"robot.urdf",
                                             "robot.base_xyz",
                                             "robot.base_rpy",
                                             "robot.tcp_link",
                                             "robot.tcp_xyz",
                                             "robot.tcp_rpy",
                                             "control_rate_hz",
                                             "sensor_timeout_s",
                                             "default_time_limit_s",
                                             "max_time_limit_s",
                                             "guard_force_n",
                                             "policy_joint_speed_rad_s",
                                             "policy_tolerance_rad",
                                             "policy_settle_time_s",
                                             "policy_observation_delay_s",
                                             "max_modes",
                                             "max_switches",
                                             "max_policy_nodes",
                                             "max_policy_edges"};

const std::string kRequestSource = "input:" + std::string(ece::bus::topics::kExecuteRequest.name);

struct Settings {
  ex::ExecutorConfig executor;
  ex::WireLimits limits;
};

Settings readSettings(const ece::service::Config& config) {
  Settings s;
  ex::ExecutorConfig& e = s.executor;
  e.control_rate_hz = config.get<double>("control_rate_hz", e.control_rate_hz);
  e.sensor_timeout_s = config.get<double>("sensor_timeout_s", e.sensor_timeout_s);
  e.default_time_limit_s = config.get<double>("default_time_limit_s", e.default_time_limit_s);
  e.max_time_limit_s = config.get<double>("max_time_limit_s", e.max_time_limit_s);
  e.guard_force_n = config.get<double>("guard_force_n", e.guard_force_n);
  e.policy_joint_speed_rad_s = config.get<double>("policy_joint_speed_rad_s", e.policy_joint_speed_rad_s);
  e.policy_tolerance_rad = config.get<double>("policy_tolerance_rad", e.policy_tolerance_rad);
  e.policy_settle_time_s = config.get<double>("policy_settle_time_s", e.policy_settle_time_s);
  e.policy_observation_delay_s = config.get<double>("policy_observation_delay_s", e.policy_observation_delay_s);
  if (ece::Status v = ex::validate(e); !v) throw ece::Error(config.source() + ": " + v.error());
  auto limit = [&](const char* key, std::size_t fallback) {
    const long v = config.get<long>(key, static_cast<long>(fallback));
    if (v < 1 || v > 1000000) throw ece::Error(config.source() + ": " + key + ": must be in [1, 1000000]");
    return static_cast<std::size_t>(v);
  };
  s.limits.max_modes = limit("max_modes", s.limits.max_modes);
  s.limits.max_switches = limit("max_switches", s.limits.max_switches);
  s.limits.max_policy_nodes = limit("max_policy_nodes", s.limits.max_policy_nodes);
  s.limits.max_policy_edges = limit("max_policy_edges", s.limits.max_policy_edges);
  return s;
}

// The robot: section. A relative URDF path is relative to the config file as it lies on
// disk (symlinks resolved), so the shipped config in build/share/ece finds the source tree's
// shared data like the source config does.
ece::robot::RobotSetup readRobot(const ece::service::Config& config) {
  if (!config.has("robot")) throw ece::Error(config.source() + ": robot: missing (urdf, tcp_link, ...)");
  std::string dir;
  if (config.source() != "<defaults>" && config.source() != "<string>") {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(fs::path(config.source()), ec);
    dir = (ec ? fs::path(config.source()) : real).parent_path().string();
  }
  auto setup = ece::robot::loadRobotSetup(config.root()["robot"], dir);
  if (!setup) throw ece::Error(config.source() + ": " + setup.error());
  return std::move(*setup);
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Which request holds the robot, and the refusals of those that came meanwhile (kept to
// answer their resends; bounded).
class RunGate {
 public:
  static constexpr std::size_t kKeep = 1024;  // a refused request must never run later from the queue
  // On the watcher's thread: nullopt = this request may run (claimed, or it already holds
  // the robot); else the refusal to send.
  std::optional<ece::msg::ExecuteResult> arrive(const ece::msg::ExecuteRequest& req, bool* fresh) {
    std::lock_guard lock(mutex_);
    const Key key{req.request().client_id(), req.request().sequence_number()};
    *fresh = false;
    if (auto it = refused_.find(key); it != refused_.end()) return it->second;
    if (!active_ || *active_ == key) {
      if (!active_) {
        active_ = key;
        active_plan_ = req.plan_id();
      }
      return std::nullopt;
    }
    ece::msg::ExecuteResult reply =
        ex::failedResultMsg(req.plan_id(), "busy: plan \"" + active_plan_ +
                                               "\" is running (one run at a time); ask again when it has ended");
    reply.request(req.request());
    reply.header().stamp(ece::bus::timeNow());
    refused_.emplace(key, reply);
    order_.push_back(key);
    if (order_.size() > kKeep) {
      refused_.erase(order_.front());
      order_.pop_front();
    }
    *fresh = true;
    return reply;
  }
  void release(const Key& key) {
    std::lock_guard lock(mutex_);
    if (active_ && *active_ == key) active_.reset();
  }

 private:
  std::mutex mutex_;
  std::optional<Key> active_;
  std::string active_plan_;
  std::map<Key, ece::msg::ExecuteResult> refused_;
  std::deque<Key> order_;
};

class Service {
 public:
  Service(Context& ctx, const Settings& settings, const ece::robot::RobotSetup& setup)
      : ctx_(ctx),
        settings_(settings),
        t0_(std::chrono::steady_clock::now()),
        robot_(
            ctx.participant(), setup.model, [this] { return secondsSince(t0_); },
            [&ctx](const std::string& source, const std::string& why) { ctx.reportError(source, why); }),
        exec_(setup, settings.executor, robot_),
        events_(ctx.participant(), ece::bus::topics::kExecutionEvents),
        beliefs_(ctx.participant(), ece::bus::topics::kBelief),
        policies_(ctx.participant(), ece::bus::topics::kPolicy),
        refusals_(ctx.participant(), ece::bus::topics::kExecuteReply),
        watcher_(ctx.participant(), ece::bus::topics::kExecuteRequest,
                 [this](ece::msg::ExecuteRequest&& req) { watch(req); }),
        server_(
            ctx.participant(), ece::bus::topics::kExecuteRequest, ece::bus::topics::kExecuteReply,
            [this](const ece::msg::ExecuteRequest& req) { return serve(req); },
            [&ctx](const std::string& err) { ctx.reportError(kRequestSource, err); }) {
    exec_.setEventSink([this](const ex::ExecutionEventRecord& e) { publishEvent(e); });
  }

 private:
  void watch(const ece::msg::ExecuteRequest& req) {
    bool fresh = false;
    auto refusal = gate_.arrive(req, &fresh);
    if (!refusal) return;
    if (fresh) {
      ctx_.reportHealth(
          HealthLevel::kWarn, kRequestSource,
          req.request().client_id() + "#" + std::to_string(req.request().sequence_number()) + ": " + refusal->error());
    }
    refusals_.publish(*refusal);  // resends of a refused request get the same answer again
  }

  ece::msg::ExecuteResult serve(const ece::msg::ExecuteRequest& req) {
    const Key key{req.request().client_id(), req.request().sequence_number()};
    bool fresh = false;
    if (auto refusal = gate_.arrive(req, &fresh)) return *refusal;
    ece::msg::ExecuteResult reply = run(req);
    gate_.release(key);
    return reply;
  }

  ece::msg::ExecuteResult run(const ece::msg::ExecuteRequest& req) {
    const std::string who = req.request().client_id() + "#" + std::to_string(req.request().sequence_number());
    auto plan = ex::fromMsg(req, settings_.limits);
    const std::string plan_id = plan ? plan->plan_id : req.plan_id();
    if (!plan) {
      ctx_.reportError(kRequestSource, who + ": " + plan.error());
      return ex::failedResultMsg(plan_id, "invalid request: " + plan.error());
    }
    if (ece::Status s = exec_.check(*plan); !s) {
      ctx_.reportError(kRequestSource, who + ": " + s.error());
      return ex::failedResultMsg(plan_id, "invalid request: " + s.error());
    }
    current_ = &req;
    last_policy_node_ = -1;
    if (!plan->approach.empty()) {
      ece::msg::Policy p = req.approach();
      p.header().stamp(ece::bus::timeNow());
      policies_.publish(p);
    }
    const double period_s = 1.0 / settings_.executor.control_rate_hz;
    if (ece::Status s = exec_.start(std::move(*plan), secondsSince(t0_)); !s) {
      current_ = nullptr;
      ctx_.reportHealth(HealthLevel::kWarn, "robot", who + ": " + s.error());
      return ex::failedResultMsg(plan_id, s.error());
    }
    ctx_.log().info("request {}: running plan {} ({} modes{})", who, plan_id, req.automaton().modes().size(),
                    req.approach().nodes().empty()
                        ? ""
                        : ", approach of " + std::to_string(req.approach().nodes().size()) + " nodes");
    // Fixed-rate loop on the steady clock; an overrun skips ahead instead of bursting.
    auto next = std::chrono::steady_clock::now();
    const auto period =
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period_s));
    while (exec_.running()) {
      next += period;
      const auto now = std::chrono::steady_clock::now();
      if (now > next + period) next = now;
      std::this_thread::sleep_until(next);
      if (ctx_.shutdownRequested()) {
        exec_.abort("cancelled: the executor is shutting down", secondsSince(t0_));
        break;
      }
      exec_.step(secondsSince(t0_));
    }
    current_ = nullptr;
    const ex::RunResult& r = *exec_.result();
    if (r.success) {
      ctx_.log().info("request {}: plan {} succeeded in {:.2f} s ({} modes)", who, plan_id, r.duration_s,
                      r.modes.size());
    } else {
      ctx_.reportHealth(HealthLevel::kWarn, "execution", "plan " + plan_id + ": " + r.error);
    }
    return ex::toMsg(r, plan_id);
  }

  void publishEvent(const ex::ExecutionEventRecord& e) {
    ece::msg::ExecutionEvent m = ex::toMsg(e, exec_.planId());
    m.header().stamp(ece::bus::timeNow());
    m.header().frame_id("world");
    events_.publish(m);
    ctx_.log().debug("event {} mode {} switch {} {}", static_cast<int>(m.type()), m.mode(), m.switch_name(),
                     m.detail());
    // The current belief while the approach runs: the planner's belief of the node reached.
    if (current_ && e.policy_node >= 0 && e.policy_node != last_policy_node_ &&
        static_cast<std::size_t>(e.policy_node) < current_->approach().nodes().size()) {
      last_policy_node_ = e.policy_node;
      beliefs_.publish(current_->approach().nodes()[static_cast<std::size_t>(e.policy_node)].belief());
    }
  }

  Context& ctx_;
  const Settings& settings_;
  const std::chrono::steady_clock::time_point t0_;
  ex::RobotLink robot_;
  ex::Executor exec_;
  ece::bus::Publisher<ece::msg::ExecutionEvent> events_;
  ece::bus::Publisher<ece::msg::Belief> beliefs_;
  ece::bus::Publisher<ece::msg::Policy> policies_;
  ece::bus::Publisher<ece::msg::ExecuteResult> refusals_;
  RunGate gate_;
  const ece::msg::ExecuteRequest* current_ = nullptr;  // the request being run (Server thread)
  int last_policy_node_ = -1;
  ece::bus::Subscriber<ece::msg::ExecuteRequest> watcher_;
  ece::bus::Server<ece::msg::ExecuteRequest, ece::msg::ExecuteResult> server_;  // last: its thread uses the rest
};

}  // namespace

int main(int argc, char** argv) {
  ece::service::ServiceInfo info;
  info.process = "contingency_executor";
  info.default_config = ece::dataPath("config/contingency_executor/contingency_executor.yaml");
  info.known_keys = kKnownKeys;
  return ece::service::run(info, argc, argv, [](Context& ctx) {
    const Settings settings = readSettings(ctx.config());
    const ece::robot::RobotSetup setup = readRobot(ctx.config());
    const ex::ArmJoints arm = ex::armJoints(setup);
    std::string joints;
    for (const std::string& n : arm.names) joints += (joints.empty() ? "" : ", ") + n;
    ctx.log().info("robot {} ({}), TCP on {}, arm joints {}; {} Hz, sensor_timeout_s {}, time limit {} s (max {} s)",
                   setup.model.name(), setup.urdf_path,
                   setup.model.links()[static_cast<std::size_t>(setup.tcp_link)].name, joints,
                   settings.executor.control_rate_hz, settings.executor.sensor_timeout_s,
                   settings.executor.default_time_limit_s, settings.executor.max_time_limit_s);
    Service service(ctx, settings, setup);
    ctx.waitForShutdown();
    return 0;
  });
}
