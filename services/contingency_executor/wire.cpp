#include "services/contingency_executor/wire.hpp"

#include "common/convert/convert.hpp"
#include "common/convert/planning.hpp"

#include <cmath>
#include <map>

namespace ece::executor {

namespace {

using ece::convert::indexed;

Status tooMany(const std::string& field, std::size_t n, const char* key, std::size_t limit) {
  return Status::fail(field + " has " + std::to_string(n) + " entries, more than " + key + " = " +
                      std::to_string(limit));
}

Result<policy::ActionType> actionFromMsg(ece::msg::ActionType a, const std::string& field) {
  switch (a) {
    case ece::msg::ACTION_CONNECT: return Result<policy::ActionType>::ok(policy::ActionType::kConnect);
    case ece::msg::ACTION_GUARDED_MOVE: return Result<policy::ActionType>::ok(policy::ActionType::kGuardedMove);
    case ece::msg::ACTION_SLIDE: return Result<policy::ActionType>::ok(policy::ActionType::kSlide);
    case ece::msg::ACTION_GUARDED_SLIDE: return Result<policy::ActionType>::ok(policy::ActionType::kGuardedSlide);
  }
  return Result<policy::ActionType>::fail(field + " = " + std::to_string(static_cast<int>(a)) +
                                          " is not an ActionType");
}

Result<ApproachPolicy> policyFromMsg(const ece::msg::Policy& msg, const WireLimits& limits) {
  using R = Result<ApproachPolicy>;
  ApproachPolicy p;
  if (msg.nodes().empty()) {
    if (!msg.edges().empty()) return R::fail("approach.edges has entries but approach.nodes is empty");
    return R::ok(p);  // no approach
  }
  if (msg.nodes().size() > limits.max_policy_nodes) {
    return R::fail(tooMany("approach.nodes", msg.nodes().size(), "max_policy_nodes", limits.max_policy_nodes));
  }
  if (msg.edges().size() > limits.max_policy_edges) {
    return R::fail(tooMany("approach.edges", msg.edges().size(), "max_policy_edges", limits.max_policy_edges));
  }
  p.joint_names = msg.joint_names();
  p.node_count = static_cast<int>(msg.nodes().size());
  p.root = msg.root() > static_cast<std::uint32_t>(p.node_count) ? p.node_count : static_cast<int>(msg.root());
  for (std::size_t i = 0; i < msg.nodes().size(); ++i) {
    if (msg.nodes()[i].id() != i) {
      return R::fail(indexed("approach.nodes", i) + ".id = " + std::to_string(msg.nodes()[i].id()) +
                     " is not its index (node ids are indices into approach.nodes)");
    }
    p.nodes.push_back({msg.nodes()[i].is_goal(), msg.nodes()[i].unsolved()});
  }
  auto sensing = ece::convert::fromMsg(msg.sensing(), "approach.sensing");
  if (!sensing) return R::fail(sensing.error());
  p.sensing = std::move(*sensing);
  for (std::size_t i = 0; i < msg.edges().size(); ++i) {
    const ece::msg::PolicyEdge& m = msg.edges()[i];
    const std::string f = indexed("approach.edges", i);
    ApproachEdge e;
    // Out-of-range ids are kept out of int range trouble and named by Executor::check.
    e.from = m.from_node() > static_cast<std::uint32_t>(p.node_count) ? p.node_count : static_cast<int>(m.from_node());
    e.to = m.to_node() > static_cast<std::uint32_t>(p.node_count) ? p.node_count : static_cast<int>(m.to_node());
    auto action = actionFromMsg(m.action(), f + ".action");
    if (!action) return R::fail(action.error());
    e.action = *action;
    e.target =
        Eigen::Map<const Eigen::VectorXd>(m.target().q().data(), static_cast<Eigen::Index>(m.target().q().size()));
    auto expected = ece::convert::fromMsg(m.expected_contact(), f + ".expected_contact");
    if (!expected) return R::fail(expected.error());
    e.expected = std::move(*expected);
    e.probability = m.probability();
    p.edges.push_back(std::move(e));
  }
  return R::ok(std::move(p));
}

}  // namespace

Result<ExecutionPlan> fromMsg(const ece::msg::ExecuteRequest& msg, const WireLimits& limits) {
  using R = Result<ExecutionPlan>;
  const ece::msg::HybridAutomaton& ha = msg.automaton();
  if (ha.modes().size() > limits.max_modes) {
    return R::fail(tooMany("automaton.modes", ha.modes().size(), "max_modes", limits.max_modes));
  }
  if (ha.switches().size() > limits.max_switches) {
    return R::fail(tooMany("automaton.switches", ha.switches().size(), "max_switches", limits.max_switches));
  }
  ExecutionPlan plan;
  plan.plan_id = msg.plan_id().empty()
                     ? msg.request().client_id() + "#" + std::to_string(msg.request().sequence_number())
                     : msg.plan_id();
  auto automaton = ece::convert::fromMsg(ha);
  if (!automaton) return R::fail("automaton: " + automaton.error());
  plan.automaton = std::move(*automaton);
  auto approach = policyFromMsg(msg.approach(), limits);
  if (!approach) return R::fail(approach.error());
  plan.approach = std::move(*approach);
  if (!std::isfinite(msg.time_limit_s()) || msg.time_limit_s() < 0) {
    return R::fail("time_limit_s = " + std::to_string(msg.time_limit_s()) +
                   " must be finite and >= 0 (0: the default)");
  }
  plan.time_limit_s = msg.time_limit_s();
  return R::ok(std::move(plan));
}

ece::msg::ExecuteResult toMsg(const RunResult& r, const std::string& plan_id) {
  ece::msg::ExecuteResult m;
  m.plan_id(plan_id);
  m.success(r.success);
  m.final_mode(r.final_mode);
  m.error(r.error);
  m.modes(r.modes);
  m.duration_s(r.duration_s);
  return m;
}

ece::msg::ExecuteResult failedResultMsg(const std::string& plan_id, const std::string& error) {
  ece::msg::ExecuteResult m;
  m.plan_id(plan_id);
  m.success(false);
  m.error(error);
  return m;
}

ece::msg::ExecutionEvent toMsg(const ExecutionEventRecord& e, const std::string& plan_id) {
  ece::msg::ExecutionEvent m;
  m.plan_id(plan_id);
  switch (e.type) {
    case ExecutionEventRecord::Type::kStarted: m.type(ece::msg::EXEC_STARTED); break;
    case ExecutionEventRecord::Type::kModeSwitched: m.type(ece::msg::EXEC_MODE_SWITCHED); break;
    case ExecutionEventRecord::Type::kSafetyStop: m.type(ece::msg::EXEC_SAFETY_STOP); break;
    case ExecutionEventRecord::Type::kSucceeded: m.type(ece::msg::EXEC_SUCCEEDED); break;
    case ExecutionEventRecord::Type::kFailed: m.type(ece::msg::EXEC_FAILED); break;
  }
  m.mode(e.mode);
  m.switch_name(e.switch_name);
  m.contact_state(ece::convert::toMsg(e.contacts));
  m.detail(e.detail);
  return m;
}

ece::msg::RobotCommand toMsg(const RobotCommand& c) {
  ece::msg::RobotCommand m;
  m.header().frame_id("world");
  switch (c.type) {
    case RobotCommand::Type::kJointPosition: m.type(ece::msg::CMD_JOINT_POSITION); break;
    case RobotCommand::Type::kCartesianPose: m.type(ece::msg::CMD_CARTESIAN_POSE); break;
    case RobotCommand::Type::kHand: m.type(ece::msg::CMD_HAND); break;
    case RobotCommand::Type::kStop: m.type(ece::msg::CMD_STOP); break;
  }
  m.joint_names(c.joint_names);
  m.positions(std::vector<double>(c.positions.data(), c.positions.data() + c.positions.size()));
  if (c.type == RobotCommand::Type::kCartesianPose)
    m.pose(ece::convert::toMsg(c.X_W_EE));
  else
    m.pose().orientation().w(1.0);  // a valid (identity) pose where none is meant
  m.max_force(c.max_force_n);
  return m;
}


Result<JointSample> fromMsg(const ece::msg::JointState& msg, const std::vector<std::string>& model_joints) {
  using R = Result<JointSample>;
  const auto& names = msg.name();
  if (msg.position().size() != names.size()) {
    return R::fail("position has " + std::to_string(msg.position().size()) + " values for " +
                   std::to_string(names.size()) + " names");
  }
  const bool has_velocity = !msg.velocity().empty();
  if (has_velocity && msg.velocity().size() != names.size()) {
    return R::fail("velocity has " + std::to_string(msg.velocity().size()) + " values for " +
                   std::to_string(names.size()) + " names (or none)");
  }
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!at.emplace(names[i], i).second) return R::fail(indexed("name", i) + " = \"" + names[i] + "\" is listed twice");
  }
  JointSample s;
  s.q.resize(static_cast<Eigen::Index>(model_joints.size()));
  Eigen::VectorXd qdot(static_cast<Eigen::Index>(model_joints.size()));
  for (std::size_t j = 0; j < model_joints.size(); ++j) {
    const auto it = at.find(model_joints[j]);
    if (it == at.end()) return R::fail("name lacks joint \"" + model_joints[j] + "\" of the robot model");
    const double q = msg.position()[it->second];
    if (!std::isfinite(q)) return R::fail(indexed("position", it->second) + " is not finite");
    s.q[static_cast<Eigen::Index>(j)] = q;
    if (has_velocity) {
      const double v = msg.velocity()[it->second];
      if (!std::isfinite(v)) return R::fail(indexed("velocity", it->second) + " is not finite");
      qdot[static_cast<Eigen::Index>(j)] = v;
    }
  }
  if (has_velocity) s.qdot = std::move(qdot);
  auto stamp = ece::convert::fromTimeMsg(msg.header().stamp(), "header.stamp");
  if (!stamp) return R::fail(stamp.error());
  s.stamp_ns = *stamp;
  return R::ok(std::move(s));
}

Result<Vector6d> fromMsg(const ece::msg::WrenchStamped& msg) {
  using R = Result<Vector6d>;
  if (msg.header().frame_id() != "EE") {
    return R::fail("header.frame_id is \"" + msg.header().frame_id() +
                   "\", not \"EE\" (the wrench on the hand in the TCP frame, README \"Robot interface\")");
  }
  auto f = ece::convert::fromMsg(msg.wrench().force(), "wrench.force");
  if (!f) return R::fail(f.error());
  auto m = ece::convert::fromMsg(msg.wrench().torque(), "wrench.torque");
  if (!m) return R::fail(m.error());
  Vector6d w;
  w << *f, *m;
  return R::ok(w);
}

}  // namespace ece::executor
