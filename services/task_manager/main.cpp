// task_manager: bin-picking orders (ece/task/order) run through detect -> plan -> execute ->
// drop off (thesis Sec. 7.2.1, Sec. 6.2.3), status on ece/task/status. A thin shell around
// ece_task_manager: the collaborators of TaskManager are implemented here over the bus,
// messages are converted by wire.hpp, and nothing from the wire is trusted.
//
//   ece_task_manager_fastdds [--config FILE] [--set key=value] [--domain N] [--log-level L]
//
// Config keys: config/task_manager.yaml (all optional; README.md "Configuration").
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/core/paths.hpp"
#include "common/service/runner.hpp"
#include "services/task_manager/task_config.hpp"
#include "services/task_manager/task_manager.hpp"
#include "services/task_manager/wire.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace {

namespace bus = ece::bus;
namespace task = ece::task;
using ece::service::Context;
using ece::service::HealthLevel;

std::int64_t wallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
std::chrono::milliseconds millis(std::int64_t ns) { return std::chrono::milliseconds(ns / 1'000'000); }
std::string topicSource(const bus::TopicSpec& t) { return "input:" + std::string(t.name); }

// Wall time, because ECE graph stamps are wall time; a shutdown ends every sleep at once.
class WallClock : public task::Clock {
 public:
  explicit WallClock(Context& ctx) : ctx_(ctx) {}
  std::int64_t nowNs() const override { return wallNs(); }
  void sleepForNs(std::int64_t ns) override {
    ctx_.waitForShutdownFor(std::max(millis(ns), std::chrono::milliseconds(1)));
  }

 private:
  Context& ctx_;
};

// The latest valid graph from perception; invalid ones are reported and dropped.
class GraphStore : public task::GraphSource {
 public:
  explicit GraphStore(Context& ctx)
      : ctx_(ctx),
        sub_(
            ctx.participant(), bus::topics::kEceGraph, [this](ece::msg::EceGraph&& msg) { accept(msg); },
            [this](const std::string& why) { ctx_.reportError(topicSource(bus::topics::kEceGraph), why); }) {}
  std::optional<task::GraphSample> latest() override {
    std::lock_guard lock(mutex_);
    return latest_;
  }

 private:
  void accept(const ece::msg::EceGraph& msg) {
    auto g = ece::convert::fromMsg(msg);
    if (!g) {
      ctx_.reportError(topicSource(bus::topics::kEceGraph), g.error() + " (keeping the previous graph)");
      return;
    }
    task::GraphSample s{std::make_shared<const ece::EceGraph>(std::move(*g)), wallNs()};
    std::lock_guard lock(mutex_);
    latest_ = std::move(s);
  }
  Context& ctx_;
  std::mutex mutex_;
  std::optional<task::GraphSample> latest_;
  bus::Subscriber<ece::msg::EceGraph> sub_;  // last: its callbacks use the members above
};

class HeldStore : public task::HeldObjectsSource {
 public:
  explicit HeldStore(Context& ctx)
      : ctx_(ctx),
        sub_(
            ctx.participant(), bus::topics::kHeldObjects,
            [this](ece::msg::HeldObjects&& msg) {
              std::lock_guard lock(mutex_);
              latest_ = task::fromMsg(msg, wallNs());
            },
            [this](const std::string& why) { ctx_.reportError(topicSource(bus::topics::kHeldObjects), why); }) {}
  std::optional<task::HeldSample> latest() override {
    std::lock_guard lock(mutex_);
    return latest_;
  }

 private:
  Context& ctx_;
  std::mutex mutex_;
  std::optional<task::HeldSample> latest_;
  bus::Subscriber<ece::msg::HeldObjects> sub_;
};

class PlannerClient : public task::GraspPlannerClient {
 public:
  explicit PlannerClient(Context& ctx)
      : ctx_(ctx), client_(ctx.participant(), bus::topics::kGraspRequest, bus::topics::kGraspReply, "task_manager") {}
  ece::Result<task::GraspPlanReply> plan(const task::GraspQuery& q, std::int64_t timeout_ns) override {
    ece::msg::GraspRequest req = task::toMsg(q);
    req.header().stamp(bus::timeNow());
    std::string why;
    auto reply = client_.call(req, millis(timeout_ns), &why, [this] { return ctx_.shutdownRequested(); });
    if (!reply) return ece::Result<task::GraspPlanReply>::fail(why);
    return ece::Result<task::GraspPlanReply>::ok(task::fromMsg(*reply));
  }

 private:
  Context& ctx_;
  bus::Client<ece::msg::GraspRequest, ece::msg::GraspPlan> client_;
};

class ExecutorClient : public task::ExecutorClient {
 public:
  explicit ExecutorClient(Context& ctx)
      : ctx_(ctx),
        client_(ctx.participant(), bus::topics::kExecuteRequest, bus::topics::kExecuteReply, "task_manager") {}
  ece::Result<task::ExecuteOutcome> execute(const task::ExecuteCall& call, std::int64_t timeout_ns) override {
    ece::msg::ExecuteRequest req = task::toMsg(call);
    req.header().stamp(bus::timeNow());
    req.header().frame_id("world");
    std::string why;
    auto reply = client_.call(req, millis(timeout_ns), &why, [this] { return ctx_.shutdownRequested(); });
    if (!reply) return ece::Result<task::ExecuteOutcome>::fail(why);
    return ece::Result<task::ExecuteOutcome>::ok(task::fromMsg(*reply));
  }

 private:
  Context& ctx_;
  bus::Client<ece::msg::ExecuteRequest, ece::msg::ExecuteResult> client_;
};

class BusSink : public task::StatusSink {
 public:
  explicit BusSink(Context& ctx) : ctx_(ctx), pub_(ctx.participant(), bus::topics::kTaskStatus) {}
  void status(const task::TaskStatus& s) override {
    ece::msg::TaskStatus msg = task::toMsg(s);
    msg.header().stamp(bus::timeNow());
    ctx_.log().info("order {}: {} picked={} attempts={} {}", s.order_id.empty() ? "-" : s.order_id,
                    task::toString(s.state), s.picked, s.attempts, s.detail);
    if (!pub_.publish(msg)) ctx_.log().warn("could not publish the status of order {}", s.order_id);
  }
  void problem(const std::string& source, const std::string& message, bool error) override {
    ctx_.reportHealth(error ? HealthLevel::kError : HealthLevel::kWarn, source, message);
  }

 private:
  Context& ctx_;
  bus::Publisher<ece::msg::TaskStatus> pub_;
};

}  // namespace

int main(int argc, char** argv) {
  ece::service::ServiceInfo info;
  info.process = "task_manager";
  info.default_config = ece::dataPath("config/task_manager/task_manager.yaml");
  info.known_keys = task::taskConfigKeys();
  return ece::service::run(info, argc, argv, [](Context& ctx) {
    const ece::Result<task::TaskConfig> config = task::parseTaskConfig(ctx.config().root(), ctx.config().source());
    if (!config) throw ece::Error(config.error());

    WallClock clock(ctx);
    GraphStore graphs(ctx);
    HeldStore held(ctx);
    PlannerClient planner(ctx);
    ExecutorClient executor(ctx);
    BusSink sink(ctx);
    task::Collaborators c;
    c.graphs = &graphs;
    c.planner = &planner;
    c.executor = &executor;
    c.held = &held;
    c.clock = &clock;
    c.sink = &sink;
    c.cancel = [&ctx] { return ctx.shutdownRequested(); };
    task::TaskManager manager(*config, c);

    task::TaskStatus idle;
    idle.detail = "idle: waiting for orders on " + std::string(bus::topics::kTaskOrder.name);
    sink.status(idle);

    // Orders are taken on their own thread, so one that arrives while another runs is
    // refused at once instead of after the running order's current call.
    bus::Subscriber<ece::msg::TaskOrder> orders(
        ctx.participant(), bus::topics::kTaskOrder, {},
        [&ctx](const std::string& why) { ctx.reportError(topicSource(bus::topics::kTaskOrder), why); });
    std::thread intake([&] {
      while (!ctx.shutdownRequested()) {
        auto msg = orders.takeFor(std::chrono::milliseconds(100));
        if (!msg) continue;
        const task::Order order = task::fromMsg(*msg);
        if (manager.offer(order)) {
          ctx.log().info("order {}: accepted ({} x {})", order.order_id, order.count, order.object_type);
        }
      }
    });
    while (!ctx.shutdownRequested()) manager.runPending(std::chrono::milliseconds(100));
    intake.join();
    return 0;
  });
}
