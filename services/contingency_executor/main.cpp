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
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace {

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
                                             "max_policy_edges",
                                             "ready_timeout_s"};

const std::string kRequestSource = "input:" + std::string(ece::bus::topics::kExecuteRequest.name);

struct Settings {
  ex::ExecutorConfig executor;
  ex::WireLimits limits;
  double ready_timeout_s = 1.0;  // a request waits this long for the robot's first readings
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
  s.ready_timeout_s = config.get<double>("ready_timeout_s", s.ready_timeout_s);
  if (!(s.ready_timeout_s >= 0.0 && s.ready_timeout_s <= 60.0)) {
    throw ece::Error(config.source() + ": ready_timeout_s: must be in [0, 60]");
  }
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

// The robot: section; a relative URDF path is relative to the config file (Config::directory).
ece::robot::RobotSetup readRobot(const ece::service::Config& config) {
  if (!config.has("robot")) throw ece::Error(config.source() + ": robot: missing (urdf, tcp_link, ...)");
  auto setup = ece::robot::loadRobotSetup(config.root()["robot"], config.directory());
  if (!setup) throw ece::Error(config.source() + ": " + setup.error());
  return std::move(*setup);
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Which request holds the robot, when each request arrived, and the refusals of those that
// came while another ran (kept to answer their resends and the Server's queue; bounded).
class RunGate {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kKeep = 1024;

  // The watcher (a reader of its own, on a vendor thread), for every request as it arrives:
  // nullopt, or the refusal to send now because another request holds the robot.
  std::optional<ece::msg::ExecuteResult> arrive(const ece::msg::ExecuteRequest& req, bool* fresh) {
    std::lock_guard lock(mutex_);
    const Key key = keyOf(req);
    *fresh = false;
    if (auto it = refused_.find(key); it != refused_.end()) return it->second;
    if (!arrivals_.count(key)) {
      arrivals_.emplace(key, Clock::now());
      arrival_order_.push_back(key);
      if (arrival_order_.size() > kKeep) {
        arrivals_.erase(arrival_order_.front());
        arrival_order_.pop_front();
      }
    }
    if (!active_ || *active_ == key) return std::nullopt;
    *fresh = true;
    return refuse(req,
                  "busy: plan \"" + active_plan_ + "\" is running (one run at a time); ask again when it has ended");
  }

  // The Server's thread, before running `req`: nullopt = it holds the robot now. A request
  // that arrived while an earlier run was active (the watcher saw it first, or both came
  // at once) is refused, never run late.
  std::optional<ece::msg::ExecuteResult> begin(const ece::msg::ExecuteRequest& req, bool* fresh) {
    std::lock_guard lock(mutex_);
    const Key key = keyOf(req);
    *fresh = false;
    if (auto it = refused_.find(key); it != refused_.end()) return it->second;
    if (auto it = arrivals_.find(key); it != arrivals_.end() && last_end_ && it->second < *last_end_) {
      *fresh = true;
      return refuse(req, "busy: plan \"" + last_plan_ +
                             "\" was running when this request arrived (one run at a time); ask again");
    }
    active_ = key;
    active_plan_ = req.plan_id();
    return std::nullopt;
  }
  void end() {
    std::lock_guard lock(mutex_);
    active_.reset();
    last_plan_ = active_plan_;
    last_end_ = Clock::now();
  }

 private:
  static Key keyOf(const ece::msg::ExecuteRequest& req) {
    return {req.request().client_id(), req.request().sequence_number()};
  }
  ece::msg::ExecuteResult refuse(const ece::msg::ExecuteRequest& req, const std::string& why) {
    ece::msg::ExecuteResult reply = ex::failedResultMsg(req.plan_id(), why);
    reply.request(req.request());
    reply.header().stamp(ece::bus::timeNow());
    const Key key = keyOf(req);
    refused_.emplace(key, reply);
    refused_order_.push_back(key);
    if (refused_order_.size() > kKeep) {
      refused_.erase(refused_order_.front());
      refused_order_.pop_front();
    }
    return reply;
  }

  std::mutex mutex_;
  std::optional<Key> active_;
  std::string active_plan_, last_plan_;
  std::optional<Clock::time_point> last_end_;
  std::map<Key, Clock::time_point> arrivals_;
  std::deque<Key> arrival_order_;
  std::map<Key, ece::msg::ExecuteResult> refused_;
  std::deque<Key> refused_order_;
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
    bool fresh = false;
    if (auto refusal = gate_.begin(req, &fresh)) {
      if (fresh) {
        ctx_.reportHealth(HealthLevel::kWarn, kRequestSource,
                          req.request().client_id() + "#" + std::to_string(req.request().sequence_number()) + ": " +
                              refusal->error());
      }
      return *refusal;
    }
    // Released however run() ends (the Server turns an exception into "internal error: ...").
    struct End {
      RunGate& gate;
      ~End() { gate.end(); }
    } end{gate_};
    return run(req);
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
    if (plan->time_limit_s > settings_.executor.max_time_limit_s) {
      ctx_.log().info("request {}: time_limit_s {} clamped to max_time_limit_s = {}", who, plan->time_limit_s,
                      settings_.executor.max_time_limit_s);
    }
    current_ = &req;
    last_policy_node_ = -1;
    if (!plan->approach.empty()) {
      ece::msg::Policy p = req.approach();
      p.header().stamp(ece::bus::timeNow());
      policies_.publish(p);
    }
    const double period_s = 1.0 / settings_.executor.control_rate_hz;
    // A robot (or simulator) started just before us may not have streamed yet.
    for (const auto until = secondsSince(t0_) + settings_.ready_timeout_s;
         !robotStreaming() && secondsSince(t0_) < until && !ctx_.shutdownRequested();) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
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

  bool robotStreaming() const {
    const ex::RobotReadings r = robot_.readings();
    const double now = secondsSince(t0_), fresh = settings_.executor.sensor_timeout_s;
    return r.has_joints && r.has_wrench && now - r.joints_received_s <= fresh && now - r.wrench_received_s <= fresh;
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
    ctx.log().info("collision geometry: {}", setup.model.loadSummary());
    Service service(ctx, settings, setup);
    ctx.waitForShutdown();
    return 0;
  });
}
