#include "common/hybrid_automaton/soma_conventions.hpp"

#include "common/core/yaml.hpp"

#include <cmath>
#include <utility>

namespace ece::soma {

namespace {

Eigen::MatrixXd column(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) m(i++, 0) = v;
  return m;
}


}  // namespace

KeyPaths KeyPaths::under(const std::string& prefix) {
  return {prefix, yaml::child(prefix, "operational_frame"), yaml::child(prefix, "rotation_speed_rad_s"),
          yaml::child(prefix, "convergence_epsilon")};
}

void readSections(const YAML::Node& parent, const std::string& prefix, ControllerTypes* ct, ControllerGains* cg,
                  SafetyLimits* sl) {
  const std::string cw = yaml::child(prefix, "controllers");
  const YAML::Node c = yaml::section(parent, prefix, "controllers");
  const std::pair<const char*, std::string*> names[] = {
      {"joint_move", &ct->joint_move}, {"cartesian_move", &ct->cartesian_move}, {"guarded_move", &ct->guarded_move},
      {"slide", &ct->slide},           {"hand", &ct->hand},                     {"hold", &ct->hold},
      {"control_set", &ct->control_set}};
  for (const auto& [key, v] : names) yaml::read(c, cw, key, v);
  yaml::read(c, cw, "hand_valves", &ct->hand_valves);

  const std::string gw = yaml::child(prefix, "gains");
  const YAML::Node g = yaml::section(parent, prefix, "gains");
  const std::pair<const char*, std::vector<double>*> lists[] = {
      {"joint_kp", &cg->joint_kp},         {"joint_kv", &cg->joint_kv},
      {"cartesian_kp", &cg->cartesian_kp}, {"cartesian_kv", &cg->cartesian_kv},
      {"control_set_js_kp", &cg->control_set_js_kp}, {"control_set_js_kd", &cg->control_set_js_kd}};
  for (const auto& [key, v] : lists) yaml::read(g, gw, key, v);
  yaml::read(g, gw, "joint_v_max_rad_s", &cg->joint_v_max_rad_s);
  yaml::read(g, gw, "joint_priority", &cg->joint_priority);
  yaml::read(g, gw, "cartesian_priority", &cg->cartesian_priority);

  const std::string sw = yaml::child(prefix, "safety");
  const YAML::Node s = yaml::section(parent, prefix, "safety");
  yaml::read(s, sw, "max_joint_speed_rad_s", &sl->max_joint_speed_rad_s);
  yaml::read(s, sw, "max_force_l1_n", &sl->max_force_l1_n);
  yaml::read(s, sw, "max_torque_l1_nm", &sl->max_torque_l1_nm);
  std::string safe_mode;
  if (yaml::read(s, sw, "safe_mode", &safe_mode)) {
    if (safe_mode == "hold") {
      sl->safe_mode = SafeMode::kHold;
    } else if (safe_mode == "gravity_compensation") {
      sl->safe_mode = SafeMode::kGravityCompensation;
    } else {
      yaml::fail(yaml::child(sw, "safe_mode"), "\"" + safe_mode + "\" is not hold or gravity_compensation");
    }
  }
}

Status validate(const Conventions& c, const KeyPaths& keys) {
  const auto key = [&](const char* section, const std::string& name) {
    return yaml::child(yaml::child(keys.prefix, section), name);
  };
  const std::pair<std::string, double> positive[] = {
      {keys.rotation_speed_rad_s, c.rotation_speed_rad_s},
      {keys.convergence_epsilon, c.convergence_epsilon},
      {key("gains", "joint_v_max_rad_s"), c.gains.joint_v_max_rad_s},
      {key("safety", "max_force_l1_n"), c.safety.max_force_l1_n},
      {key("safety", "max_torque_l1_nm"), c.safety.max_torque_l1_nm},
  };
  for (const auto& [k, v] : positive) {
    if (!std::isfinite(v) || v <= 0.0) return Status::fail(k + " must be > 0");
  }
  const std::string speeds = key("safety", "max_joint_speed_rad_s");
  const std::vector<double>& limits = c.safety.max_joint_speed_rad_s;
  if (limits.empty()) return Status::fail(speeds + " is empty");
  for (std::size_t i = 0; i < limits.size(); ++i) {
    if (!std::isfinite(limits[i]) || limits[i] <= 0.0) return Status::fail(yaml::item(speeds, i) + " must be > 0");
  }
  // Gains: one per joint (the joint count is that of safety.max_joint_speed_rad_s) or one
  // per task-space axis; all >= 0.
  const std::size_t joints = limits.size();
  const std::pair<const char*, const std::vector<double>*> gains[] = {
      {"joint_kp", &c.gains.joint_kp},         {"joint_kv", &c.gains.joint_kv},
      {"control_set_js_kp", &c.gains.control_set_js_kp}, {"control_set_js_kd", &c.gains.control_set_js_kd},
      {"cartesian_kp", &c.gains.cartesian_kp}, {"cartesian_kv", &c.gains.cartesian_kv}};
  for (const auto& [name, v] : gains) {
    const std::string k = key("gains", name);
    const bool task_space = std::string(name).rfind("cartesian", 0) == 0;
    if (task_space && v->size() != 6) return Status::fail(k + " must have 6 values (x, y, z, roll, pitch, yaw)");
    if (!task_space && v->size() != joints) {
      return Status::fail(k + " has " + std::to_string(v->size()) + " values but " + speeds + " has " +
                          std::to_string(joints) + " joints");
    }
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!std::isfinite((*v)[i]) || (*v)[i] < 0.0) return Status::fail(yaml::item(k, i) + " must be >= 0");
    }
  }
  if (!std::isfinite(c.gains.joint_priority) || !std::isfinite(c.gains.cartesian_priority)) {
    return Status::fail(key("gains", "joint_priority") + " and " + key("gains", "cartesian_priority") +
                        " must be finite");
  }
  const ControllerTypes& ct = c.controllers;
  if (ct.hand != "SoftHandController" && ct.hand != "SimpleRBOHandController") {
    return Status::fail(key("controllers", "hand") + " \"" + ct.hand +
                        "\" is not a hand controller we can write goals for (SoftHandController, "
                        "SimpleRBOHandController)");
  }
  if (ct.hand_valves < 1 || ct.hand_valves > 64) {
    return Status::fail(key("controllers", "hand_valves") + " must be in [1, 64]");
  }
  const std::pair<std::string, const std::string*> names[] = {
      {key("controllers", "joint_move"), &ct.joint_move},
      {key("controllers", "cartesian_move"), &ct.cartesian_move},
      {key("controllers", "guarded_move"), &ct.guarded_move},
      {key("controllers", "slide"), &ct.slide},
      {key("controllers", "hand"), &ct.hand},
      {key("controllers", "hold"), &ct.hold},
      {key("controllers", "control_set"), &ct.control_set},
      {keys.operational_frame, &c.operational_frame},
  };
  for (const auto& [k, v] : names) {
    if (v->empty()) return Status::fail(k + " is empty");
  }
  return Status::ok();
}

Eigen::MatrixXd columnOf(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

HaController Writer::controller(const std::string& name, const std::string& type, const std::string& role,
                                double priority) {
  HaController c;
  c.name = name;
  c.type = type;
  c.attributes["role"] = role;
  c.matrices["completion_times"] = Eigen::MatrixXd();
  c.matrices["a_max"] = Eigen::MatrixXd();
  c.parameters["reinterpolation"] = 0;
  c.parameters["priority"] = priority;
  return c;
}

HaController Writer::jointController(const std::string& name, const std::string& type,
                                     const std::string& role) const {
  HaController c = controller(name, type, role, c_.gains.joint_priority);
  c.matrices["kp"] = columnOf(c_.gains.joint_kp);
  c.matrices["kv"] = columnOf(c_.gains.joint_kv);
  c.matrices["v_max"] = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(joints()), 1, c_.gains.joint_v_max_rad_s);
  c.attributes["interpolation_type"] = "cubic";
  return c;
}

HaController Writer::taskController(const std::string& name, const std::string& type, const std::string& role,
                                    double v_m_s) const {
  HaController c = controller(name, type, role, c_.gains.cartesian_priority);
  c.matrices["kp"] = columnOf(c_.gains.cartesian_kp);
  c.matrices["kv"] = columnOf(c_.gains.cartesian_kv);
  c.matrices["v_max"] = column({v_m_s, c_.rotation_speed_rad_s});
  c.attributes["operational_frame"] = c_.operational_frame;
  return c;
}

HaController Writer::cartesianMove(const std::string& name, const Eigen::Matrix4d& X_goal, double v_m_s) const {
  HaController c = taskController(name, c_.controllers.cartesian_move, "cartesian_move", v_m_s);
  c.goal = X_goal;
  c.attributes["interpolation_type"] = "cubic";
  c.attributes["reference_frame"] = "world";
  return c;
}

HaController Writer::guardedMove(const std::string& name, const std::string& type, const Eigen::Vector3d& t_W,
                                 double v_m_s) const {
  HaController c = relativeMove(name, type, t_W, v_m_s);
  c.attributes["role"] = "guarded_move";
  return c;
}

HaController Writer::relativeMove(const std::string& name, const std::string& type, const Eigen::Vector3d& t_W,
                                  double v_m_s) const {
  HaController c = taskController(name, type, "cartesian_move", v_m_s);
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topRightCorner<3, 1>() = t_W;
  c.goal = X;
  c.goal_is_relative = true;
  c.attributes["interpolation_type"] = "linear";
  c.attributes["reference_frame"] = "world";
  return c;
}

HaController Writer::hand(const std::string& name, bool close, double valve_time_s) const {
  HaController c = controller(name, c_.controllers.hand, close ? "hand_close" : "hand_open", 0.0);
  c.matrices["kp"] = Eigen::MatrixXd();
  c.matrices["kv"] = Eigen::MatrixXd();
  c.matrices["v_max"] = Eigen::MatrixXd();
  if (c_.controllers.hand == "SoftHandController") {
    const Eigen::Index n = c_.controllers.hand_valves;
    c.goal = Eigen::MatrixXd::Zero(n, 2);
    c.goal.col(0).setConstant(close ? 1.0 : -1.0);
    Eigen::MatrixXd valve_times = Eigen::MatrixXd::Zero(n, 2);
    valve_times.col(1).setConstant(valve_time_s);
    c.matrices["valve_times"] = valve_times;
    c.goal_is_relative = true;  // as hatools writes it
  } else {
    c.goal = column({close ? 1.0 : 0.0});
  }
  return c;
}

HaController Writer::hold(const std::string& name) const {
  HaController c = jointController(name, c_.controllers.hold, "hold");
  c.goal = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(joints()), 1);
  c.goal_is_relative = true;  // stay where the mode started
  return c;
}

HaController Writer::jointMove(const std::string& name, const std::string& type, const std::vector<double>& q) const {
  HaController c = jointController(name, type, "joint_move");
  c.goal = columnOf(q);
  return c;
}

HaJumpCondition Writer::atJoints(const HaController& c, double tolerance_rad) {
  HaJumpCondition j;
  j.sensor_type = "JointConfigurationSensor";
  j.criterion = JumpCriterion::kNormLInf;
  j.controller = c.name;
  j.epsilon = tolerance_rad;
  return j;
}

HaJumpCondition Writer::converged(const HaController& c) const {
  HaJumpCondition j;
  j.sensor_type = "FramePoseSensor";
  j.sensor_frame = c_.operational_frame;
  j.sensor_reference_frame = c.attributes.at("reference_frame");
  j.criterion = JumpCriterion::kNormTransform;
  j.controller = c.name;
  j.goal_is_relative = c.goal_is_relative;
  j.norm_weights = column({0.1, 1.0});
  j.epsilon = c_.convergence_epsilon;
  return j;
}

HaJumpCondition Writer::elapsed(double seconds) {
  HaJumpCondition j;
  j.sensor_type = "ClockSensor";
  j.criterion = JumpCriterion::kThreshUpperBound;
  j.goal = column({seconds});
  j.goal_is_relative = true;  // time since the mode started
  return j;
}

std::map<std::string, Eigen::MatrixXd> Writer::controlSetGains() const {
  const std::string& set = c_.controllers.control_set;
  if (set != "NakamuraControlSet" && set != "TPNakamuraControlSet") return {};
  return {{"js_kp", columnOf(c_.gains.control_set_js_kp)}, {"js_kd", columnOf(c_.gains.control_set_js_kd)}};
}

HaControlMode Writer::mode(const std::string& name, std::vector<HaController> controllers) const {
  HaControlMode m;
  m.name = name;
  m.control_set_type = c_.controllers.control_set;
  m.control_set_name = name + "_set";
  m.control_set_matrices = controlSetGains();
  m.controllers = std::move(controllers);
  return m;
}

void Writer::addSafetySwitches(HybridAutomaton& ha, const std::string& source) const {
  const auto n = static_cast<Eigen::Index>(joints());
  HaJumpCondition joint_speed;
  joint_speed.sensor_type = "JointVelocitySensor";
  joint_speed.criterion = JumpCriterion::kNormLInf;
  joint_speed.goal = Eigen::MatrixXd::Zero(n, 1);
  joint_speed.norm_weights = Eigen::MatrixXd(n, 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    joint_speed.norm_weights(i, 0) = 1.0 / c_.safety.max_joint_speed_rad_s[static_cast<std::size_t>(i)];
  }
  joint_speed.epsilon = 1.0;  // max_i |qdot_i| / limit_i >= 1
  joint_speed.negate = true;  // fire when the norm is NOT below epsilon
  HaJumpCondition force;
  force.sensor_type = "ForceTorqueSensor";
  force.sensor_frame = "EE";  // the raw measurement: the only other F/T frame is world
  force.criterion = JumpCriterion::kNormL1;
  force.goal = Eigen::MatrixXd::Zero(6, 1);
  force.norm_weights = column({1, 1, 1, 0, 0, 0});
  force.epsilon = c_.safety.max_force_l1_n;
  force.negate = true;
  HaJumpCondition torque = force;
  torque.norm_weights = column({0, 0, 0, 1, 1, 1});
  torque.epsilon = c_.safety.max_torque_l1_nm;
  for (const auto& [suffix, cond] : {std::pair{"joint_speed_limit", &joint_speed}, std::pair{"force_limit", &force},
                                     std::pair{"torque_limit", &torque}}) {
    HaControlSwitch s;
    s.name = source + "_" + suffix;
    s.source = source;
    s.target = kSafeMode;
    s.is_safety = true;
    s.conditions.push_back(*cond);
    ha.switches.push_back(std::move(s));
  }
}

// The safe mode, until the task manager takes over (Idle mode, Sec. 7.2.1): hold the
// joints, or Soma's gravity compensation (an empty rxControlSet); see SafeMode.
HaControlMode Writer::safeMode() const {
  HaControlMode safe;
  safe.name = kSafeMode;
  safe.control_set_name = std::string(kSafeMode) + "_set";
  safe.is_safe = true;
  if (c_.safety.safe_mode == SafeMode::kHold) {
    safe.control_set_type = c_.controllers.control_set;
    safe.control_set_matrices = controlSetGains();
    safe.controllers.push_back(hold("stop"));
  } else {
    safe.control_set_type = "rxControlSet";
  }
  return safe;
}

void Writer::finish(HybridAutomaton& ha, std::vector<Step> steps) const {
  if (!steps.empty()) ha.initial_mode = steps.front().mode.name;
  for (Step& step : steps) {
    for (Exit& e : step.exits) {
      HaControlSwitch s;
      s.name = e.name;
      s.source = step.mode.name;
      s.target = e.target;
      s.conditions.push_back(std::move(e.condition));
      ha.switches.push_back(std::move(s));
    }
    addSafetySwitches(ha, step.mode.name);
    ha.modes.push_back(std::move(step.mode));
  }
  ha.modes.push_back(safeMode());
}

}  // namespace ece::soma
