#include "services/contingency_executor/executor.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

namespace ece::executor {

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }
std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
std::string nodeName(int node) { return "approach:node_" + std::to_string(node); }

using ContactKey = std::set<std::pair<std::string, std::string>>;
ContactKey keyOf(const ContactSet& c) {
  ContactKey k;
  for (const Contact& x : c) k.emplace(x.robot_link, x.surface);
  return k;
}

bool isGuarded(policy::ActionType a) {
  return a == policy::ActionType::kGuardedMove || a == policy::ActionType::kGuardedSlide;
}

}  // namespace

const char* toString(RobotCommand::Type type) {
  switch (type) {
    case RobotCommand::Type::kJointPosition: return "CMD_JOINT_POSITION";
    case RobotCommand::Type::kCartesianPose: return "CMD_CARTESIAN_POSE";
    case RobotCommand::Type::kHand: return "CMD_HAND";
    case RobotCommand::Type::kStop: return "CMD_STOP";
  }
  return "?";
}

bool sameContacts(const ContactSet& a, const ContactSet& b) { return keyOf(a) == keyOf(b); }

bool contactChanged(const policy::SensorModel& s, const ContactSet& now, const ContactSet& start) {
  if (s.kind != policy::SensorKind::kContactState) return !sameContacts(now, start);
  return !policy::sameObservation(s, policy::observe(s, now), policy::observe(s, start));
}

std::string describe(const ContactSet& contacts) {
  const ContactKey k = keyOf(contacts);
  if (k.empty()) return "free space";
  std::string out = "{";
  for (const auto& [link, surface] : k) out += (out.size() > 1 ? ", " : "") + link + "/" + surface;
  return out + "}";
}

Status validate(const ExecutorConfig& c) {
  auto positive = [](const char* key, double v, double max) -> Status {
    if (!(v > 0.0) || !(v <= max))
      return Status::fail(std::string(key) + " = " + num(v) + " must be in (0, " + num(max) + "]");
    return Status::ok();
  };
  for (Status s :
       {positive("control_rate_hz", c.control_rate_hz, 10000.0), positive("sensor_timeout_s", c.sensor_timeout_s, 60.0),
        positive("default_time_limit_s", c.default_time_limit_s, 1e6),
        positive("max_time_limit_s", c.max_time_limit_s, 1e6),
        positive("policy_joint_speed_rad_s", c.policy_joint_speed_rad_s, 100.0),
        positive("policy_tolerance_rad", c.policy_tolerance_rad, 1.0),
        positive("policy_settle_time_s", c.policy_settle_time_s, 600.0)}) {
    if (!s) return s;
  }
  if (!(c.guard_force_n >= 0.0) || !std::isfinite(c.guard_force_n)) {
    return Status::fail("guard_force_n = " + num(c.guard_force_n) + " must be finite and >= 0");
  }
  if (!(c.policy_observation_delay_s >= 0.0) || !(c.policy_observation_delay_s <= 60.0)) {
    return Status::fail("policy_observation_delay_s = " + num(c.policy_observation_delay_s) + " must be in [0, 60]");
  }
  if (c.default_time_limit_s > c.max_time_limit_s) {
    return Status::fail("default_time_limit_s = " + num(c.default_time_limit_s) +
                        " is above max_time_limit_s = " + num(c.max_time_limit_s));
  }
  return Status::ok();
}

std::vector<int> ApproachPolicy::outgoing(int node) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (edges[i].from == node) out.push_back(static_cast<int>(i));
  }
  return out;
}

ArmJoints armJoints(const robot::RobotSetup& setup) {
  const std::vector<int> dofs = setup.armDofs();
  const std::vector<std::string> all = setup.model.jointNames();
  ArmJoints arm;
  arm.dofs = dofs;
  for (int d : dofs) arm.names.push_back(all[static_cast<std::size_t>(d)]);
  return arm;
}

Executor::Executor(const robot::RobotSetup& setup, ExecutorConfig config, RobotInterface& robot)
    : setup_(setup), config_(config), robot_(robot), arm_(armJoints(setup)) {}

Status Executor::checkPolicy(const ApproachPolicy& p) const {
  const robot::RobotModel& model = setup_.model;
  const std::vector<std::string> names = model.jointNames();
  if (p.joint_names.empty()) return Status::fail("approach.joint_names is empty but the policy has nodes");
  std::vector<int> dofs;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < p.joint_names.size(); ++i) {
    const std::string& n = p.joint_names[i];
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end()) {
      std::string list;
      for (const std::string& x : names) list += (list.empty() ? "" : ", ") + x;
      return Status::fail("approach.joint_names[" + std::to_string(i) + "] = " + quoted(n) +
                          " is not an active joint of " + model.name() + " (joints: " + list + ")");
    }
    if (!seen.insert(n).second) {
      return Status::fail("approach.joint_names[" + std::to_string(i) + "] = " + quoted(n) + " is listed twice");
    }
    dofs.push_back(static_cast<int>(it - names.begin()));
  }
  if (p.root < 0 || p.root >= p.node_count) {
    return Status::fail("approach.root = " + std::to_string(p.root) + " is not a node (the policy has " +
                        std::to_string(p.node_count) + ")");
  }
  const int n = static_cast<int>(p.joint_names.size());
  // The structure -- one action per node, probabilities summing to 1, distinct sibling
  // observations, an action at every node that is neither a goal nor unsolved, no cycle --
  // is the rule every policy reader shares (common/policy).
  std::vector<policy::GraphNode> nodes(static_cast<std::size_t>(p.node_count));
  for (std::size_t i = 0; i < p.nodes.size() && i < nodes.size(); ++i) nodes[i] = p.nodes[i];
  std::vector<policy::GraphEdge> graph;
  for (const ApproachEdge& e : p.edges) {
    policy::GraphEdge g;
    g.from = e.from;
    g.to = e.to;
    g.type = e.action;
    g.target = e.target;
    g.observation = e.expected;
    g.probability = e.probability;
    graph.push_back(std::move(g));
  }
  if (auto s = policy::checkPolicyGraph(nodes, graph, p.sensing, "approach"); !s) return s;
  for (std::size_t i = 0; i < p.edges.size(); ++i) {
    const ApproachEdge& e = p.edges[i];
    const std::string f = "approach.edges[" + std::to_string(i) + "]";
    if (e.target.size() != n) {
      return Status::fail(f + ".target has " + std::to_string(e.target.size()) + " values, approach.joint_names has " +
                          std::to_string(n));
    }
    for (int k = 0; k < n; ++k) {
      const double q = e.target[k];
      const int d = dofs[static_cast<std::size_t>(k)];
      if (!std::isfinite(q)) return Status::fail(f + ".target[" + std::to_string(k) + "] is not finite");
      if (!model.isContinuous(d) && (q < model.lowerLimits()[d] - 1e-6 || q > model.upperLimits()[d] + 1e-6)) {
        return Status::fail(f + ".target[" + std::to_string(k) + "] = " + num(q) + " is outside the limits [" +
                            num(model.lowerLimits()[d]) + ", " + num(model.upperLimits()[d]) + "] of " +
                            p.joint_names[static_cast<std::size_t>(k)]);
      }
    }
    for (std::size_t c = 0; c < e.expected.size(); ++c) {
      if (e.expected[c].robot_link.empty() || e.expected[c].surface.empty()) {
        return Status::fail(f + ".expected_contact.contacts[" + std::to_string(c) + "] has an empty name");
      }
    }
  }
  return Status::ok();
}

ModeOptions Executor::modeOptions(const HybridAutomaton& ha, const std::string& mode) const {
  ModeOptions o{config_.guard_force_n, config_.guard_force_n};
  if (config_.guard_force_n <= 0.0) return o;
  // A slide ends on a force switch (the wall pushing back with F_grasp): its guard must stay
  // above that switch's threshold, or the robot would hold before the switch can fire. Decision:
  // 1.2 x the highest force threshold of the mode's regular switches, at least guard_force_n.
  for (const HaControlSwitch& sw : ha.switches) {
    if (sw.is_safety || sw.source != mode) continue;
    for (const HaJumpCondition& c : sw.conditions) {
      if (c.sensor_type != "ForceTorqueSensor" || c.negate || c.goal.size() < 3) continue;
      const Eigen::Map<const Eigen::VectorXd> g(c.goal.data(), c.goal.size());
      o.slide_guard_force_n = std::max(o.slide_guard_force_n, 1.2 * g.head<3>().norm());
    }
  }
  return o;
}

Status Executor::check(const ExecutionPlan& plan) const {
  const HybridAutomaton& ha = plan.automaton;
  if (Status s = validate(ha); !s) return Status::fail("automaton: " + s.error());
  if (!std::isfinite(plan.time_limit_s) || plan.time_limit_s < 0) {
    return Status::fail("time_limit_s = " + num(plan.time_limit_s) + " must be finite and >= 0 (0: the default)");
  }
  for (const HaControlMode& m : ha.modes) {
    auto p = ModeProgram::compile(m, arm_, modeOptions(ha, m.name));
    if (!p) return Status::fail("automaton: " + p.error());
  }
  // Every condition once on neutral readings shaped like this robot's: the evaluator
  // refuses what it could not evaluate mid-run (a 7-joint limit on a 6-joint arm).
  HaReadings neutral;
  neutral.joint_positions = Eigen::VectorXd::Zero(arm_.size());
  neutral.joint_velocities = Eigen::VectorXd::Zero(arm_.size());
  for (std::size_t i = 0; i < ha.switches.size(); ++i) {
    const HaControlSwitch& sw = ha.switches[i];
    const HaControlMode* source = ha.findMode(sw.source);
    for (std::size_t k = 0; k < sw.conditions.size(); ++k) {
      const HaJumpCondition& c = sw.conditions[k];
      const std::string where = "automaton: switch " + quoted(sw.name) + " condition " + std::to_string(k);
      if ((c.sensor_type == "FramePoseSensor" || c.sensor_type == "FrameOrientationSensor" ||
           c.sensor_type == "FrameDisplacementSensor") &&
          !c.sensor_frame.empty() && c.sensor_frame != "EE" && c.sensor_frame != "world") {
        if (setup_.model.linkIndex(c.sensor_frame) < 0) {
          return Status::fail(where + ": " + c.sensor_type + " frame_id " + quoted(c.sensor_frame) +
                              " is not EE, world or a link of " + setup_.model.name());
        }
        neutral.frames[c.sensor_frame] = Eigen::Matrix4d::Identity();
      }
      Eigen::MatrixXd goal = c.goal;
      if (!c.controller.empty() && source) {
        if (const HaController* ctl = source->findController(c.controller)) goal = ctl->goal;
      }
      auto holds = conditionHolds(c, goal, neutral, neutral);
      if (!holds) {
        return Status::fail(where + " (" + c.sensor_type + "): " + holds.error() + " (the arm has " +
                            std::to_string(arm_.size()) + " joints)");
      }
    }
  }
  if (!plan.approach.empty()) {
    if (Status s = checkPolicy(plan.approach); !s) return s;
  }
  return Status::ok();
}

Status Executor::start(ExecutionPlan plan, double now_s) {
  if (running()) return Status::fail("busy: plan " + quoted(plan_.plan_id) + " is running (one run at a time)");
  if (Status s = check(plan); !s) return s;
  const RobotReadings r = robot_.readings();
  if (!r.has_joints || now_s - r.joints_received_s > config_.sensor_timeout_s) {
    return Status::fail("no joint state from the robot within sensor_timeout_s = " + num(config_.sensor_timeout_s) +
                        " s; the robot was not moved");
  }
  if (!r.has_wrench || now_s - r.wrench_received_s > config_.sensor_timeout_s) {
    return Status::fail("no wrench from the robot within sensor_timeout_s = " + num(config_.sensor_timeout_s) +
                        " s; the robot was not moved");
  }
  if (r.q.size() != setup_.model.dof() || r.qdot.size() != setup_.model.dof()) {
    return Status::fail("joint readings have " + std::to_string(r.q.size()) + " values, the model has " +
                        std::to_string(setup_.model.dof()) + " joints");
  }

  plan_ = std::move(plan);
  programs_.clear();
  for (const HaControlMode& m : plan_.automaton.modes) {
    programs_.emplace(m.name, ModeProgram::compile(m, arm_, modeOptions(plan_.automaton, m.name)).value());
  }
  extra_frames_.clear();
  for (const HaControlSwitch& sw : plan_.automaton.switches) {
    for (const HaJumpCondition& c : sw.conditions) {
      if (!c.sensor_frame.empty() && c.sensor_frame != "EE" && c.sensor_frame != "world" &&
          setup_.model.linkIndex(c.sensor_frame) >= 0 &&
          std::find(extra_frames_.begin(), extra_frames_.end(), c.sensor_frame) == extra_frames_.end()) {
        extra_frames_.push_back(c.sensor_frame);
      }
    }
  }
  time_limit_s_ =
      plan_.time_limit_s > 0 ? std::min(plan_.time_limit_s, config_.max_time_limit_s) : config_.default_time_limit_s;
  start_s_ = now_s;
  result_.reset();
  modes_.clear();
  monitor_.reset();
  program_ = nullptr;
  contacts_ = r.contacts;
  policy_node_ = -1;
  if (!plan_.approach.empty()) {
    const std::vector<std::string> names = setup_.model.jointNames();
    policy_dofs_.clear();
    for (const std::string& n : plan_.approach.joint_names) {
      policy_dofs_.push_back(static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin()));
    }
    mode_name_ = nodeName(plan_.approach.root);
    phase_ = Phase::kPolicyMove;
    emit(ExecutionEventRecord::Type::kStarted, "",
         "approach policy of " + std::to_string(plan_.approach.node_count) + " nodes, then automaton " +
             quoted(plan_.automaton.name));
    startPolicyNode(plan_.approach.root, r, now_s);
  } else {
    mode_name_ = plan_.automaton.initial_mode;
    phase_ = Phase::kAutomaton;
    emit(ExecutionEventRecord::Type::kStarted, "", "automaton " + quoted(plan_.automaton.name));
    startAutomaton(r, now_s);
  }
  return Status::ok();
}

HaReadings Executor::haReadings(const RobotReadings& r, double now_s) const {
  HaReadings h;
  h.time_s = now_s - start_s_;
  h.joint_positions = arm_.select(r.q);
  h.joint_velocities = arm_.select(r.qdot);
  h.ee_pose = setup_.tcpPose(r.q).matrix();
  h.wrench = r.wrench_EE;
  for (const std::string& f : extra_frames_) {
    h.frames[f] = (setup_.X_WB * setup_.model.linkPose(r.q, setup_.model.linkIndex(f))).matrix();
  }
  return h;
}

void Executor::emit(ExecutionEventRecord::Type type, const std::string& switch_name, const std::string& detail) {
  if (!sink_) return;
  ExecutionEventRecord e;
  e.type = type;
  e.mode = mode_name_;
  e.switch_name = switch_name;
  e.contacts = contacts_;
  e.detail = detail;
  e.policy_node = phase_ == Phase::kPolicyMove || phase_ == Phase::kPolicyObserve ? policy_node_ : -1;
  sink_(e);
}

void Executor::send(const std::vector<RobotCommand>& commands) {
  for (const RobotCommand& c : commands) robot_.send(c);
}

void Executor::finish(bool success, const std::string& error, double now_s, bool stop) {
  if (stop) robot_.send(RobotCommand{});  // kStop, before anything else of this cycle
  RunResult r;
  r.success = success;
  r.final_mode = mode_name_;
  r.error = error;
  r.modes = modes_;
  r.duration_s = now_s - start_s_;
  result_ = std::move(r);
  phase_ = Phase::kDone;
  emit(success ? ExecutionEventRecord::Type::kSucceeded : ExecutionEventRecord::Type::kFailed, "",
       success ? "came to rest in mode " + quoted(mode_name_) : error);
}

void Executor::abort(const std::string& why, double now_s) {
  if (running()) finish(false, why, now_s, true);
}

Status Executor::enterMode(const std::string& name, const HaReadings& at_entry, const RobotReadings& r, double now_s) {
  auto monitor = HaModeMonitor::enter(plan_.automaton, name, at_entry);
  if (!monitor) return Status::fail(monitor.error());
  monitor_.emplace(std::move(*monitor));
  mode_name_ = name;
  modes_.push_back(name);
  program_ = &programs_.at(name);
  if (Status s = program_->begin(setup_.tcpPose(r.q), arm_.select(r.q), now_s); !s) return s;
  // A mode whose only exits are safety switches is where the automaton comes to rest
  // ("finished" keeps its safety switches, so terminalModes() would not list it).
  bool regular_exit = false;
  for (const HaControlSwitch* sw : plan_.automaton.switchesFrom(name)) regular_exit |= !sw->is_safety;
  phase_ = regular_exit ? Phase::kAutomaton : Phase::kRest;
  return Status::ok();
}

void Executor::startAutomaton(const RobotReadings& r, double now_s) {
  const HaReadings h = haReadings(r, now_s);
  const std::string& initial = plan_.automaton.initial_mode;
  if (Status s = enterMode(initial, h, r, now_s); !s) {
    finish(false, "cannot enter mode " + quoted(initial) + ": " + s.error(), now_s, true);
    return;
  }
  if (program_->isSafe()) {
    finish(false, "the initial mode " + quoted(initial) + " is the safe mode", now_s, true);
    return;
  }
  send(program_->commands(now_s, r.wrench_EE));
}

void Executor::stepAutomaton(const RobotReadings& r, double now_s) {
  const HaReadings h = haReadings(r, now_s);
  auto active = monitor_->firstActive(h);
  if (!active) {
    finish(false, "cannot evaluate the switches of mode " + quoted(mode_name_) + ": " + active.error(), now_s, true);
    return;
  }
  if (const HaControlSwitch* sw = *active) {
    const HaControlMode* target = plan_.automaton.findMode(sw->target);
    if (sw->is_safety || (target && target->is_safe)) {
      robot_.send(RobotCommand{});  // CMD_STOP in the cycle the switch fired
      const std::string from = mode_name_;
      mode_name_ = sw->target;
      modes_.push_back(sw->target);
      const std::string why = "safety switch " + quoted(sw->name) + " fired in mode " + quoted(from) + " (" +
                              monitor_->measured(*sw, h) + ")";
      emit(ExecutionEventRecord::Type::kSafetyStop, sw->name, why);
      finish(false, why, now_s, false);
      return;
    }
    const std::string from = mode_name_;
    if (Status s = enterMode(sw->target, h, r, now_s); !s) {
      finish(false, "cannot enter mode " + quoted(sw->target) + ": " + s.error(), now_s, true);
      return;
    }
    emit(ExecutionEventRecord::Type::kModeSwitched, sw->name, quoted(from) + " -> " + quoted(sw->target));
  } else if (phase_ == Phase::kRest) {
    // Entered last cycle, and no safety switch fired since: the automaton has come to rest.
    send(program_->commands(now_s, r.wrench_EE));
    finish(true, "", now_s, false);
    return;
  }
  send(program_->commands(now_s, r.wrench_EE));
}

void Executor::startPolicyNode(int node, const RobotReadings& r, double now_s) {
  policy_node_ = node;
  mode_name_ = nodeName(node);
  modes_.push_back(mode_name_);
  const std::vector<int> out = plan_.approach.outgoing(node);
  if (out.empty() && static_cast<std::size_t>(node) < plan_.approach.nodes.size() &&
      plan_.approach.nodes[static_cast<std::size_t>(node)].unsolved) {
    finish(false,
           "unsolved contingency: the policy ends at node " + std::to_string(node) +
               " without an action (its planner stopped before connecting it to the goal)",
           now_s, true);
    return;
  }
  if (out.empty()) {
    // A leaf: the approach is done, the automaton takes over from where the arm is.
    phase_ = Phase::kAutomaton;
    const std::string from = mode_name_;
    startAutomaton(r, now_s);
    if (running()) {
      emit(ExecutionEventRecord::Type::kModeSwitched, "approach:done",
           quoted(from) + " -> " + quoted(plan_.automaton.initial_mode));
    }
    return;
  }
  const ApproachEdge& e = plan_.approach.edges[static_cast<std::size_t>(out[0])];
  policy_q0_.resize(static_cast<int>(policy_dofs_.size()));
  for (std::size_t k = 0; k < policy_dofs_.size(); ++k) policy_q0_[static_cast<int>(k)] = r.q[policy_dofs_[k]];
  policy_target_ = e.target;
  policy_duration_s_ = (policy_target_ - policy_q0_).cwiseAbs().maxCoeff() / config_.policy_joint_speed_rad_s;
  policy_edge_start_s_ = now_s;
  policy_start_contacts_ = r.contacts;
  phase_ = Phase::kPolicyMove;
  stepPolicy(r, now_s);
}

void Executor::stepPolicy(const RobotReadings& r, double now_s) {
  const std::vector<int> out = plan_.approach.outgoing(policy_node_);
  const ApproachEdge& e = plan_.approach.edges[static_cast<std::size_t>(out[0])];
  Eigen::VectorXd q(static_cast<int>(policy_dofs_.size()));
  for (std::size_t k = 0; k < policy_dofs_.size(); ++k) q[static_cast<int>(k)] = r.q[policy_dofs_[k]];
  RobotCommand cmd;
  cmd.type = RobotCommand::Type::kJointPosition;
  cmd.joint_names = plan_.approach.joint_names;

  if (phase_ == Phase::kPolicyMove) {
    const double t = now_s - policy_edge_start_s_;
    const double s = interpolationProgress(t, policy_duration_s_, false);
    if (isGuarded(e.action) && contactChanged(plan_.approach.sensing, r.contacts, policy_start_contacts_)) {
      // A guarded action ends at the first contact change: hold where the arm is.
      policy_target_ = q;
      phase_ = Phase::kPolicyObserve;
      policy_observe_at_s_ = now_s + config_.policy_observation_delay_s;
    } else if (s >= 1.0 && (q - policy_target_).cwiseAbs().maxCoeff() <= config_.policy_tolerance_rad) {
      phase_ = Phase::kPolicyObserve;
      policy_observe_at_s_ = now_s + config_.policy_observation_delay_s;
    } else if (t > policy_duration_s_ + config_.policy_settle_time_s) {
      finish(false,
             "approach edge " + std::to_string(out[0]) + " (node " + std::to_string(e.from) + " -> " +
                 std::to_string(e.to) + "): target not reached within " + num(policy_duration_s_) + " + " +
                 num(config_.policy_settle_time_s) + " s (joint error " +
                 num((q - policy_target_).cwiseAbs().maxCoeff()) + " rad)",
             now_s, true);
      return;
    } else {
      cmd.positions = policy_q0_ + s * (policy_target_ - policy_q0_);
      robot_.send(cmd);
      return;
    }
  }
  // Observe: rest at the target until the contact events of the motion have arrived.
  if (now_s < policy_observe_at_s_) {
    cmd.positions = policy_target_;
    robot_.send(cmd);
    return;
  }
  // The branch rule of every policy reader (common/policy): the policy's sensor model decides
  // what of the contact state counts (patches, normals, surfaces).
  const ContactSet& observed = r.contacts;
  const policy::SensorModel& sensing = plan_.approach.sensing;
  std::vector<policy::Observation> candidates;
  for (int i : out) candidates.push_back(policy::observe(sensing, plan_.approach.edges[static_cast<std::size_t>(i)].expected));
  const int k = policy::selectBranch(sensing, candidates, policy::observe(sensing, observed));
  if (k >= 0) {
    const int i = out[static_cast<std::size_t>(k)];
    const ApproachEdge& child = plan_.approach.edges[static_cast<std::size_t>(i)];
    const std::string from = mode_name_;
    mode_name_ = nodeName(child.to);
    policy_node_ = child.to;
    emit(ExecutionEventRecord::Type::kModeSwitched, "approach:edge_" + std::to_string(i),
         quoted(from) + " -> " + quoted(mode_name_) + ", observed " + describe(observed));
    startPolicyNode(child.to, r, now_s);
    return;
  }
  std::string expected;
  for (int i : out) expected += (expected.empty() ? "" : " or ") + describe(plan_.approach.edges[static_cast<std::size_t>(i)].expected);
  finish(false, "unexpected observation: got " + describe(observed) + ", policy expects " + expected, now_s, true);
}

void Executor::step(double now_s) {
  if (!running()) return;
  const RobotReadings r = robot_.readings();
  contacts_ = r.contacts;
  if (now_s - r.joints_received_s > config_.sensor_timeout_s) {
    finish(false,
           "sensor silence: no joint state for " + num(now_s - r.joints_received_s) +
               " s (sensor_timeout_s = " + num(config_.sensor_timeout_s) + ") in mode " + quoted(mode_name_),
           now_s, true);
    return;
  }
  if (now_s - r.wrench_received_s > config_.sensor_timeout_s) {
    finish(false,
           "sensor silence: no wrench for " + num(now_s - r.wrench_received_s) +
               " s (sensor_timeout_s = " + num(config_.sensor_timeout_s) + ") in mode " + quoted(mode_name_),
           now_s, true);
    return;
  }
  if (now_s - start_s_ > time_limit_s_) {
    finish(false, "time limit of " + num(time_limit_s_) + " s exceeded in mode " + quoted(mode_name_), now_s, true);
    return;
  }
  switch (phase_) {
    case Phase::kPolicyMove:
    case Phase::kPolicyObserve: stepPolicy(r, now_s); break;
    case Phase::kAutomaton:
    case Phase::kRest: stepAutomaton(r, now_s); break;
    case Phase::kIdle:
    case Phase::kDone: break;
  }
}

}  // namespace ece::executor
