#include "services/task_manager/wire.hpp"

#include <cmath>

namespace ece::task {

Order fromMsg(const ece::msg::TaskOrder& msg) {
  Order o;
  o.order_id = msg.order_id();
  o.object_type = msg.object_type();
  o.count = msg.count();
  o.source = msg.source();
  o.destination = msg.destination();
  return o;
}

ece::msg::TaskOrder toMsg(const Order& order) {
  ece::msg::TaskOrder msg;
  msg.order_id(order.order_id);
  msg.object_type(order.object_type);
  msg.count(order.count);
  msg.source(order.source);
  msg.destination(order.destination);
  return msg;
}

ece::msg::TaskState toMsg(TaskState state) {
  switch (state) {
    case TaskState::kIdle: return ece::msg::TASK_IDLE;
    case TaskState::kDetect: return ece::msg::TASK_DETECT;
    case TaskState::kPlan: return ece::msg::TASK_PLAN;
    case TaskState::kExecute: return ece::msg::TASK_EXECUTE;
    case TaskState::kDropOff: return ece::msg::TASK_DROP_OFF;
    case TaskState::kDone: return ece::msg::TASK_DONE;
    case TaskState::kFailed: return ece::msg::TASK_FAILED;
  }
  return ece::msg::TASK_FAILED;
}

ece::msg::TaskStatus toMsg(const TaskStatus& status) {
  ece::msg::TaskStatus msg;
  msg.order_id(status.order_id);
  msg.state(toMsg(status.state));
  msg.count(status.count);
  msg.picked(status.picked);
  msg.attempts(status.attempts);
  msg.detail(status.detail);
  return msg;
}

ece::msg::GraspRequest toMsg(const GraspQuery& q) {
  ece::msg::GraspRequest msg;
  msg.object_type(q.object_type);
  msg.end_effector(q.end_effector);
  msg.mode(q.mode == "random"   ? ece::msg::SELECT_RANDOM
           : q.mode == "sample" ? ece::msg::SELECT_SAMPLE
                                : ece::msg::SELECT_BEST);
  msg.min_probability(q.min_probability);
  msg.check_motion(q.check_motion);
  msg.start_node("");  // free space: every grasp starts from wherever the last motion ended
  msg.alpha_deg(q.alpha_deg);
  msg.beta_deg(q.beta_deg);
  msg.seed(q.seed);
  return msg;
}

GraspPlanReply fromMsg(const ece::msg::GraspPlan& msg) {
  GraspPlanReply r;
  if (!msg.success()) {
    r.error = msg.error().empty() ? "the grasp planner failed without a reason" : msg.error();
    return r;
  }
  Result<HybridAutomaton> ha = ece::convert::fromMsg(msg.automaton());
  if (!ha) {
    r.error = "invalid GraspPlan: automaton: " + ha.error();
    return r;
  }
  if (!std::isfinite(msg.strategy().probability())) {
    r.error = "invalid GraspPlan: strategy.probability is not finite";
    return r;
  }
  r.success = true;
  r.automaton = std::move(*ha);
  r.strategy = ece::convert::describe(msg.strategy());
  r.probability = msg.strategy().probability();
  return r;
}

ece::msg::ExecuteRequest toMsg(const ExecuteCall& call) {
  ece::msg::ExecuteRequest msg;
  msg.plan_id(call.plan_id);
  msg.automaton(ece::convert::toMsg(call.automaton));
  msg.time_limit_s(call.time_limit_s);
  return msg;
}

ExecuteOutcome fromMsg(const ece::msg::ExecuteResult& msg) {
  ExecuteOutcome o;
  o.success = msg.success();
  o.error = msg.error();
  if (!o.success && o.error.empty()) o.error = "the executor failed without a reason";
  o.final_mode = msg.final_mode();
  o.modes = msg.modes();
  o.duration_s = std::isfinite(msg.duration_s()) ? msg.duration_s() : 0.0;
  return o;
}

HeldSample fromMsg(const ece::msg::HeldObjects& msg, std::int64_t received_ns) {
  HeldSample h;
  h.object_type = msg.object_type();
  h.count = msg.count();
  h.received_ns = received_ns;
  return h;
}

}  // namespace ece::task
