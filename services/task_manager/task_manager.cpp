// The order state machine (task_manager.hpp; README.md "States" has the same in prose).
#include "services/task_manager/task_manager.hpp"

#include "common/core/format.hpp"
#include "common/core/object_catalog.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ece::task {

namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();

std::int64_t toNs(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
std::string seconds(double s) { return formatNumber(s) + " s"; }
// Names from the wire are echoed in reasons; a hostile one is cut short.
std::string quoted(const std::string& s) {
  constexpr std::size_t kMax = 64;
  return "\"" + (s.size() <= kMax ? s : s.substr(0, kMax) + "...") + "\"";
}

bool isSafeMode(const HybridAutomaton& ha, const std::string& mode) {
  const HaControlMode* m = ha.findMode(mode);
  return m && m->is_safe;
}

}  // namespace

const char* toString(TaskState state) {
  switch (state) {
    case TaskState::kIdle: return "TASK_IDLE";
    case TaskState::kDetect: return "TASK_DETECT";
    case TaskState::kPlan: return "TASK_PLAN";
    case TaskState::kExecute: return "TASK_EXECUTE";
    case TaskState::kDropOff: return "TASK_DROP_OFF";
    case TaskState::kDone: return "TASK_DONE";
    case TaskState::kFailed: return "TASK_FAILED";
  }
  return "TASK_UNKNOWN";
}

std::uint32_t objectsInGraph(const EceGraph& graph, const std::string& object_type) {
  std::uint64_t n = 0;
  for (const EceNode& node : graph.nodes) {
    if ((node.kind == EcKind::kPile || node.kind == EcKind::kObject) && node.object_type == object_type &&
        node.pile_cardinality > 0) {
      n += static_cast<std::uint64_t>(node.pile_cardinality);
    }
  }
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(n, std::numeric_limits<std::uint32_t>::max()));
}

TaskManager::TaskManager(TaskConfig config, Collaborators collaborators)
    : config_(std::move(config)), c_(std::move(collaborators)) {
  if (!c_.graphs || !c_.planner || !c_.executor || !c_.held || !c_.clock || !c_.sink) {
    throw Error("TaskManager: every collaborator must be set");
  }
  if (Status ok = validate(config_); !ok) throw Error("TaskManager: " + ok.error());
  scene_changed_ns_ = kNever;
}

Status TaskManager::check(const Order& o) const {
  if (o.order_id.empty()) return Status::fail("order_id is empty");
  if (o.order_id.size() > config_.max_order_id_chars) {
    return Status::fail("order_id has " + std::to_string(o.order_id.size()) + " characters, more than " +
                        "max_order_id_chars = " + std::to_string(config_.max_order_id_chars));
  }
  if (o.object_type.empty()) return Status::fail("object_type is empty (known: " + objectTypeNames() + ")");
  if (!objectTypeFromString(o.object_type)) {
    return Status::fail("object_type " + quoted(o.object_type) +
                        " is not in the object catalog (known: " + objectTypeNames() + ")");
  }
  if (o.count == 0) return Status::fail("count is 0: an order picks at least one object");
  if (!o.source.empty() && o.source != config_.source) {
    return Status::fail("source " + quoted(o.source) + " is not a place this task manager picks from (" +
                        quoted(config_.source) + ")");
  }
  if (!o.destination.empty() && o.destination != config_.destination) {
    return Status::fail("destination " + quoted(o.destination) + " is not a place this task manager delivers to (" +
                        quoted(config_.destination) + ")");
  }
  if (const auto g = c_.graphs->latest(); g && g->graph) {
    const std::uint32_t n = objectsInGraph(*g->graph, o.object_type);
    if (o.count > n) {
      return Status::fail("count " + std::to_string(o.count) + " is more than the " + config_.source +
                          " holds: the latest ECE graph shows " + std::to_string(n) + " " + o.object_type);
    }
  }
  return Status::ok();
}

void TaskManager::publish(const TaskStatus& status) {
  std::lock_guard plock(publish_mutex_);
  {
    std::lock_guard lock(mutex_);
    if (status.order_id == active_id_ || active_id_.empty()) current_ = status;
  }
  c_.sink->status(status);
}

Status TaskManager::offer(const Order& order) {
  Status why = check(order);
  std::optional<TaskStatus> running;
  {
    std::lock_guard lock(mutex_);
    const bool active = running_ || pending_.has_value();
    if (active && order.order_id == active_id_) {
      // Keep the running order's status as it is: a refusal under its id would overwrite it.
      c_.sink->problem("input:ece/task/order",
                       "order " + quoted(order.order_id) + " is already " + (running_ ? "running" : "pending") +
                           "; the repeat is ignored",
                       false);
      return Status::ok();
    }
    if (why && active) {
      why = Status::fail("order " + quoted(active_id_) +
                         " is running: one order at a time (send this one when that one has ended)");
    }
    if (why) {
      pending_ = order;
      active_id_ = order.order_id;
      pending_cv_.notify_all();
      return Status::ok();
    }
    if (active) running = current_;
  }
  TaskStatus refused;
  refused.order_id = order.order_id;
  refused.state = TaskState::kFailed;
  refused.count = order.count;
  refused.detail = "refused: " + why.error();
  {
    std::lock_guard plock(publish_mutex_);
    c_.sink->status(refused);
    // The status topic keeps one sample for late joiners: make it the running order's again.
    if (running) c_.sink->status(*running);
  }
  c_.sink->problem("input:ece/task/order", "order " + quoted(order.order_id) + " refused: " + why.error(), true);
  return why;
}

std::optional<TaskStatus> TaskManager::runPending(std::chrono::milliseconds wait) {
  Order order;
  {
    std::unique_lock lock(mutex_);
    if (!pending_cv_.wait_for(lock, wait, [&] { return pending_.has_value(); })) return std::nullopt;
    order = *pending_;
    pending_.reset();
    running_ = true;
  }
  TaskStatus end = runOrder(order);
  {
    std::lock_guard lock(mutex_);
    running_ = false;
    active_id_.clear();
  }
  publish(end);
  return end;
}

bool TaskManager::busy() const {
  std::lock_guard lock(mutex_);
  return running_ || pending_.has_value();
}

TaskStatus TaskManager::current() const {
  std::lock_guard lock(mutex_);
  return current_;
}

// ------------------------------------------------------------------------ one order

TaskStatus TaskManager::runOrder(const Order& order) {
  const TaskConfig& cfg = config_;
  Clock& clock = *c_.clock;
  const std::int64_t started_ns = clock.nowNs();
  const std::string& type = order.object_type;

  TaskStatus st;
  st.order_id = order.order_id;
  st.count = order.count;
  std::string last_failure;  // the reason of the last failure (a plan or an attempt)
  std::string note;          // what the last round ended with, for the next DETECT status
  int plan_failures = 0;     // in a row
  bool first_look = true;
  std::int64_t failed_plan_graph = kNever;  // the graph a failed plan used: wait for a newer one

  const auto cancelled = [&] { return c_.cancel && c_.cancel(); };
  // Every state change and every new detail is a status.
  const auto set = [&](TaskState state, const std::string& text) {
    st.state = state;
    st.detail = text;
    publish(st);
  };
  // The final status (runPending publishes it once the order no longer counts as running).
  const auto end = [&](TaskState state, const std::string& text) {
    st.state = state;
    st.detail = text;
    if (state == TaskState::kFailed) {
      c_.sink->problem("order", "order " + quoted(order.order_id) + " failed: " + text, false);
    }
    return st;
  };
  const auto withLast = [&](const std::string& text) {
    return last_failure.empty() ? text : text + "; last failure: " + last_failure;
  };
  const auto attemptName = [&](std::uint32_t n) { return "attempt " + std::to_string(n); };
  const std::string kCancelled = "cancelled: the task manager is shutting down";

  // A graph counts as a new look once it is later (by stamp or receipt) than the end of our
  // last motion plus the settle time, and later than the graph a failed plan was made on.
  const auto freshKey = [&](const GraphSample& s) {
    return cfg.fresh_by == Freshness::kStamp ? s.graph->stamp_ns : s.received_ns;
  };
  const auto waitGraph = [&]() -> std::optional<GraphSample> {
    const std::int64_t deadline = clock.nowNs() + toNs(cfg.timeouts.detect_s);
    const std::int64_t scene = scene_changed_ns_ == kNever ? kNever : scene_changed_ns_ + toNs(cfg.scene_settle_s);
    const std::int64_t after = std::max(scene, failed_plan_graph);
    for (;;) {
      if (auto s = c_.graphs->latest(); s && s->graph && (after == kNever || freshKey(*s) > after)) return s;
      if (cancelled() || clock.nowNs() >= deadline) return std::nullopt;
      clock.sleepForNs(toNs(cfg.poll_s));
    }
  };
  // What the hand holds once ece/held_objects has not changed for held_settle_s after `since`.
  const auto waitHeld = [&](std::int64_t since) -> Result<HeldSample> {
    const std::int64_t deadline = since + toNs(cfg.timeouts.held_s);
    const std::int64_t settle = toNs(cfg.timeouts.held_settle_s);
    std::optional<HeldSample> last;
    std::int64_t changed = since;
    for (;;) {
      if (auto s = c_.held->latest()) {
        if (!last || s->count != last->count || (s->count > 0 && s->object_type != last->object_type)) {
          changed = std::max(since, s->received_ns);
        }
        last = s;
      }
      const std::int64_t now = clock.nowNs();
      if (last && now - changed >= settle) return Result<HeldSample>::ok(*last);
      if (cancelled()) return Result<HeldSample>::fail(kCancelled);
      if (now >= deadline) {
        if (!last) {
          return Result<HeldSample>::fail("no HeldObjects on ece/held_objects within timeouts.held_s = " +
                                          seconds(cfg.timeouts.held_s) + ": cannot tell what the hand holds");
        }
        c_.sink->problem("held_objects",
                         "ece/held_objects did not settle within timeouts.held_s = " + seconds(cfg.timeouts.held_s) +
                             "; using the latest (" + std::to_string(last->count) + " " + last->object_type + ")",
                         false);
        return Result<HeldSample>::ok(*last);
      }
      clock.sleepForNs(toNs(cfg.poll_s));
    }
  };
  // Runs one of the task manager's own motions (plan_id <order>/<attempt>/<automaton name>);
  // `what` names it in the failure ("the retreat", "the drop-off over the tote").
  const auto runMotion = [&](HybridAutomaton automaton, std::uint32_t attempt, const std::string& what) -> Status {
    ExecuteCall call;
    call.plan_id = order.order_id + "/" + std::to_string(attempt) + "/" + automaton.name;
    call.automaton = std::move(automaton);
    call.time_limit_s = cfg.execute_time_limit_s;
    const Result<ExecuteOutcome> out = c_.executor->execute(call, toNs(cfg.timeouts.drop_off_s));
    scene_changed_ns_ = clock.nowNs();
    if (!out) return Status::fail("the contingency executor did not answer: " + out.error());
    if (!out->success) return Status::fail(what + " failed in mode " + quoted(out->final_mode) + ": " + out->error);
    return Status::ok();
  };
  // Out of the bin and home, after a grasp that held nothing.
  const auto retreat = [&](std::uint32_t attempt) -> Status {
    return runMotion(buildRetreatAutomaton(cfg.drop_off), attempt, "the retreat");
  };
  // Carry to `place` and let go; then the hand must be empty.
  const auto dropOff = [&](const DropOffPlace& place, std::uint32_t attempt) -> Status {
    if (Status moved = runMotion(buildDropOffAutomaton(cfg.drop_off, place), attempt, "the drop-off over the " + place.name);
        !moved)
      return moved;
    const Result<HeldSample> after = waitHeld(scene_changed_ns_);
    if (!after) return Status::fail(after.error());
    if (after->count > 0) {
      return Status::fail("the hand still holds " + std::to_string(after->count) + " " + after->object_type +
                          " after opening over the " + place.name);
    }
    return Status::ok();
  };

  for (;;) {
    if (cancelled()) return end(TaskState::kFailed, kCancelled);
    if (st.picked >= st.count) {
      return end(TaskState::kDone, "done: picked " + std::to_string(st.picked) + " " + type + " in " +
                                       std::to_string(st.attempts) + " grasp attempts");
    }
    if (cfg.timeouts.order_s > 0.0 && clock.nowNs() - started_ns >= toNs(cfg.timeouts.order_s)) {
      return end(TaskState::kFailed, withLast("timeouts.order_s = " + seconds(cfg.timeouts.order_s) + " passed"));
    }
    if (st.attempts >= static_cast<std::uint32_t>(cfg.max_attempts)) {
      return end(TaskState::kFailed, withLast("max_attempts = " + std::to_string(cfg.max_attempts) + " reached"));
    }
    const std::uint32_t attempt = st.attempts + 1;

    // DETECT: a look at the scene as it is now.
    set(TaskState::kDetect, (note.empty() ? attemptName(attempt) : note) + "; waiting for a new ECE graph");
    note.clear();
    const std::optional<GraphSample> graph = waitGraph();
    if (cancelled()) return end(TaskState::kFailed, kCancelled);
    if (!graph) {
      c_.sink->problem("perception", "no new ECE graph on ece/ece_graph within timeouts.detect_s", true);
      return end(TaskState::kFailed,
                 withLast("no ECE graph newer than the last scene change within timeouts.detect_s = " +
                          seconds(cfg.timeouts.detect_s) + " (is perception running?)"));
    }
    const std::uint32_t in_bin = objectsInGraph(*graph->graph, type);
    if (first_look && in_bin < st.count) {
      return end(TaskState::kFailed, "refused: count " + std::to_string(st.count) + " is more than the " + cfg.source +
                                         " holds: the ECE graph shows " + std::to_string(in_bin) + " " + type);
    }
    if (in_bin == 0) {
      return end(TaskState::kFailed,
                 withLast("the " + cfg.source + " holds no more " + type + " (the ECE graph shows none)"));
    }
    first_look = false;

    // PLAN
    set(TaskState::kPlan, attemptName(attempt) + ": planning a grasp (" + std::to_string(in_bin) + " " + type +
                              " in the " + cfg.source + ")");
    GraspQuery query;
    query.object_type = type;
    query.end_effector = cfg.grasp.end_effector;
    query.mode = cfg.grasp.mode;
    query.min_probability = cfg.grasp.min_probability;
    query.check_motion = cfg.grasp.check_motion;
    query.alpha_deg = cfg.grasp.alpha_deg;
    query.beta_deg = cfg.grasp.beta_deg;
    query.seed = cfg.grasp.seed + attempt;
    Result<GraspPlanReply> plan = c_.planner->plan(query, toNs(cfg.timeouts.plan_s));
    if (cancelled()) return end(TaskState::kFailed, kCancelled);
    if (!plan) {
      c_.sink->problem("grasp_planner", "the grasp planner did not answer: " + plan.error(), true);
      return end(TaskState::kFailed, withLast("the grasp planner did not answer: " + plan.error()));
    }
    if (plan->success) {
      if (Status ok = validate(plan->automaton); !ok) {
        plan->success = false;
        plan->error = "the plan's hybrid automaton is invalid: " + ok.error();
      }
    }
    if (!plan->success) {
      ++plan_failures;
      last_failure = "planning failed: " + plan->error;
      if (plan_failures >= cfg.max_plan_failures) {
        return end(TaskState::kFailed, "planning failed " + std::to_string(plan_failures) +
                                           " times in a row (max_plan_failures); last: " + plan->error);
      }
      failed_plan_graph = freshKey(*graph);  // the same graph would give the same answer
      note = attemptName(attempt) + ": " + last_failure;
      continue;
    }
    plan_failures = 0;
    failed_plan_graph = kNever;

    // EXECUTE
    st.attempts = attempt;
    std::string strategy = plan->strategy.empty() ? plan->automaton.name : plan->strategy;
    set(TaskState::kExecute, attemptName(attempt) + ": executing " + strategy +
                                 " (p = " + formatNumber(std::round(plan->probability * 1000.0) / 1000.0) + ")");
    ExecuteCall call;
    call.plan_id = order.order_id + "/" + std::to_string(attempt);
    call.automaton = plan->automaton;
    call.time_limit_s = cfg.execute_time_limit_s;
    const Result<ExecuteOutcome> out = c_.executor->execute(call, toNs(cfg.timeouts.execute_s));
    scene_changed_ns_ = clock.nowNs();
    if (cancelled()) return end(TaskState::kFailed, kCancelled);
    if (!out) {
      c_.sink->problem("contingency_executor", "the contingency executor did not answer: " + out.error(), true);
      return end(TaskState::kFailed, withLast("the contingency executor did not answer: " + out.error()));
    }
    std::string failure;  // of this attempt
    if (!out->success) {
      failure = "execution failed in mode " + quoted(out->final_mode) + ": " + out->error;
      if (cfg.safety_stop_fails_order && isSafeMode(plan->automaton, out->final_mode)) {
        return end(TaskState::kFailed, "safety stop in " + attemptName(attempt) + " (" + failure +
                                           "); the robot holds in its safe mode (safety_stop_fails_order)");
      }
    }

    // DROP_OFF: what did the grasp get? (Sec. 6.2.3)
    set(TaskState::kDropOff, attemptName(attempt) + ": " + (failure.empty() ? "" : failure + "; ") +
                                 "waiting for ece/held_objects to settle");
    const Result<HeldSample> held = waitHeld(scene_changed_ns_);
    if (!held) return end(TaskState::kFailed, held.error());
    const std::uint32_t needed = st.count - st.picked;
    if (held->count == 0) {
      last_failure = failure.empty() ? "the grasp held nothing" : failure;
      note = attemptName(attempt) + " failed: " + last_failure;
      if (cfg.drop_off.raise_m > 0.0 || !cfg.drop_off.home_joint_config_rad.empty()) {
        set(TaskState::kDropOff, note + "; the arm leaves the " + cfg.source);
        if (Status ok = retreat(attempt); !ok) {
          return end(TaskState::kFailed, "leaving the " + cfg.source + " after " + attemptName(attempt) + " failed: " + ok.error());
        }
      }
      continue;
    }
    if (held->object_type != type || held->count > needed) {
      const std::string why =
          held->object_type != type
              ? "the hand holds " + std::to_string(held->count) + " " + held->object_type + ", not " + type
              : "the hand holds " + std::to_string(held->count) + ", the order needs " + std::to_string(needed);
      set(TaskState::kDropOff, attemptName(attempt) + ": " + why + ": dropping them back into the " + cfg.source);
      if (Status ok = dropOff(cfg.bin, attempt); !ok) {
        return end(TaskState::kFailed, "dropping back into the " + cfg.source + " failed: " + ok.error());
      }
      last_failure = why + " (dropped back into the " + cfg.source + ")";
      note = attemptName(attempt) + " failed: " + last_failure;
      continue;
    }
    set(TaskState::kDropOff,
        attemptName(attempt) + ": carrying " + std::to_string(held->count) + " " + type + " to the " + cfg.destination);
    if (Status ok = dropOff(cfg.tote, attempt); !ok) {
      return end(TaskState::kFailed, "delivering to the " + cfg.destination + " failed: " + ok.error());
    }
    st.picked += held->count;
    note = attemptName(attempt) + ": delivered " + std::to_string(held->count) + " " + type;
  }
}

}  // namespace ece::task
