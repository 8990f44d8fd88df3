// The drop-off automata (drop_off.hpp). Controllers and conditions are written the way the
// grasp planner writes them (its automaton_builder.cpp), so an executor that runs a grasp
// plan runs these, and a Soma HA manager reads both the same way.
#include "services/task_manager/drop_off.hpp"

#include <Eigen/LU>

#include <cmath>
#include <utility>

namespace ece::task {

namespace {

Eigen::MatrixXd column(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) m(i++, 0) = v;
  return m;
}

Eigen::MatrixXd vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

bool allFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

class Builder {
 public:
  explicit Builder(const DropOffParams& p) : p_(p), hw_(p.hardware) {}

  HaController controller(const std::string& name, const std::string& type, const std::string& role,
                          double priority) const {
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
  HaController taskController(const std::string& name, const std::string& role) const {
    HaController c = controller(name, hw_.cartesian_move, role, hw_.cartesian_priority);
    c.matrices["kp"] = vec(hw_.cartesian_kp);
    c.matrices["kv"] = vec(hw_.cartesian_kv);
    c.matrices["v_max"] = column({p_.move_speed_m_s, hw_.rotation_speed_rad_s});
    c.attributes["operational_frame"] = hw_.operational_frame;
    return c;
  }
  // Straight up by `dz` from wherever the mode starts: X_goal = [I, t] X_entry.
  HaController raise(double dz) const {
    HaController c = taskController("raise_hand", "guarded_move");
    c.goal = Eigen::Matrix4d::Identity();
    c.goal(2, 3) = dz;
    c.goal_is_relative = true;
    c.attributes["interpolation_type"] = "linear";
    c.attributes["reference_frame"] = "world";
    return c;
  }
  HaController moveTo(const Eigen::Matrix4d& X_W_EE) const {
    HaController c = taskController("go_above_place", "cartesian_move");
    c.goal = X_W_EE;
    c.attributes["interpolation_type"] = "cubic";
    c.attributes["reference_frame"] = "world";
    return c;
  }
  HaController openHand() const {
    HaController c = controller("open_hand", hw_.hand, "hand_open", 0.0);
    c.matrices["kp"] = Eigen::MatrixXd();
    c.matrices["kv"] = Eigen::MatrixXd();
    c.matrices["v_max"] = Eigen::MatrixXd();
    if (hw_.hand == "SoftHandController") {
      const Eigen::Index n = hw_.hand_valves;
      c.goal = Eigen::MatrixXd::Zero(n, 2);
      c.goal.col(0).setConstant(-1.0);  // vent every valve
      Eigen::MatrixXd valve_times = Eigen::MatrixXd::Zero(n, 2);
      valve_times.col(1).setConstant(p_.hand_open_time_s);
      c.matrices["valve_times"] = valve_times;
      c.goal_is_relative = true;  // as hatools writes it
    } else {
      c.goal = column({0.0});  // SimpleRBOHandController: 0 open
    }
    return c;
  }
  HaController hold(const std::string& name) const {
    const auto n = static_cast<Eigen::Index>(hw_.max_joint_speed_rad_s.size());
    HaController c = controller(name, hw_.hold, "hold", hw_.joint_priority);
    c.matrices["kp"] = vec(hw_.joint_kp);
    c.matrices["kv"] = vec(hw_.joint_kv);
    c.matrices["v_max"] = Eigen::MatrixXd::Constant(n, 1, hw_.joint_v_max_rad_s);
    c.attributes["interpolation_type"] = "cubic";
    c.goal = Eigen::MatrixXd::Zero(n, 1);
    c.goal_is_relative = true;  // stay where the mode started
    return c;
  }

  // The controller's pose goal is reached (relative goals: relative to the mode's start, in
  // the controller's reference frame).
  HaJumpCondition converged(const HaController& c) const {
    HaJumpCondition j;
    j.sensor_type = "FramePoseSensor";
    j.sensor_frame = hw_.operational_frame;
    j.sensor_reference_frame = c.attributes.at("reference_frame");
    j.criterion = JumpCriterion::kNormTransform;
    j.controller = c.name;
    j.goal_is_relative = c.goal_is_relative;
    j.norm_weights = column({0.1, 1.0});
    j.epsilon = hw_.convergence_epsilon;
    return j;
  }
  static HaJumpCondition elapsed(double seconds) {
    HaJumpCondition j;
    j.sensor_type = "ClockSensor";
    j.criterion = JumpCriterion::kThreshUpperBound;
    j.goal = column({seconds});
    j.goal_is_relative = true;  // time since the mode started
    return j;
  }

  std::map<std::string, Eigen::MatrixXd> controlSetGains() const {
    if (hw_.control_set != "NakamuraControlSet" && hw_.control_set != "TPNakamuraControlSet") return {};
    return {{"js_kp", vec(hw_.control_set_js_kp)}, {"js_kd", vec(hw_.control_set_js_kd)}};
  }
  HaControlMode mode(const std::string& name, std::vector<HaController> controllers) const {
    HaControlMode m;
    m.name = name;
    m.control_set_type = hw_.control_set;
    m.control_set_name = name + "_set";
    m.control_set_matrices = controlSetGains();
    m.controllers = std::move(controllers);
    return m;
  }

  // Sec. 7.2.3: one switch per hardware limit from `mode` to the safe mode (separate
  // switches: a switch's conditions are ANDed).
  void addSafetySwitches(HybridAutomaton& ha, const std::string& source) const {
    const auto n = static_cast<Eigen::Index>(hw_.max_joint_speed_rad_s.size());
    HaJumpCondition joint_speed;
    joint_speed.sensor_type = "JointVelocitySensor";
    joint_speed.criterion = JumpCriterion::kNormLInf;
    joint_speed.goal = Eigen::MatrixXd::Zero(n, 1);
    joint_speed.norm_weights = Eigen::MatrixXd(n, 1);
    for (Eigen::Index i = 0; i < n; ++i) {
      joint_speed.norm_weights(i, 0) = 1.0 / hw_.max_joint_speed_rad_s[static_cast<std::size_t>(i)];
    }
    joint_speed.epsilon = 1.0;  // max_i |qdot_i| / limit_i > 1 fires
    joint_speed.negate = true;
    HaJumpCondition force;
    force.sensor_type = "ForceTorqueSensor";
    force.sensor_frame = "EE";
    force.criterion = JumpCriterion::kNormL1;
    force.goal = Eigen::MatrixXd::Zero(6, 1);
    force.norm_weights = column({1, 1, 1, 0, 0, 0});
    force.epsilon = hw_.max_force_l1_n;
    force.negate = true;
    HaJumpCondition torque = force;
    torque.norm_weights = column({0, 0, 0, 1, 1, 1});
    torque.epsilon = hw_.max_torque_l1_nm;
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

  HaControlMode safeMode() const {
    HaControlMode safe;
    safe.name = kSafeMode;
    safe.control_set_name = std::string(kSafeMode) + "_set";
    safe.is_safe = true;
    if (hw_.safe_mode == SafeMode::kHold) {
      safe.control_set_type = hw_.control_set;
      safe.control_set_matrices = controlSetGains();
      safe.controllers.push_back(hold("stop"));
    } else {
      safe.control_set_type = "rxControlSet";  // Soma's gravity compensation
    }
    return safe;
  }

  static constexpr const char* kSafeMode = "safety_stop";

 private:
  const DropOffParams& p_;
  const HardwareParams& hw_;
};

}  // namespace

Status validate(const DropOffParams& p) {
  const HardwareParams& hw = p.hardware;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!std::isfinite(p.raise_m) || p.raise_m < 0.0) return Status::fail("drop_off.raise_m must be >= 0");
  if (!positive(p.move_speed_m_s)) return Status::fail("drop_off.move_speed_m_s must be > 0");
  if (!positive(p.hand_open_time_s)) return Status::fail("drop_off.hand_open_time_s must be > 0");
  if (hw.cartesian_move.empty()) return Status::fail("hardware.controllers.cartesian_move must not be empty");
  if (hw.hold.empty()) return Status::fail("hardware.controllers.hold must not be empty");
  if (hw.control_set.empty()) return Status::fail("hardware.controllers.control_set must not be empty");
  if (hw.hand != "SoftHandController" && hw.hand != "SimpleRBOHandController") {
    return Status::fail("hardware.controllers.hand: \"" + hw.hand +
                        "\" is not a hand whose goals we write (SoftHandController, SimpleRBOHandController)");
  }
  if (hw.hand_valves < 1 || hw.hand_valves > 64)
    return Status::fail("hardware.controllers.hand_valves must be in [1, 64]");
  if (hw.operational_frame.empty()) return Status::fail("hardware.operational_frame must not be empty");
  const std::size_t n = hw.max_joint_speed_rad_s.size();
  if (n == 0) return Status::fail("hardware.safety.max_joint_speed_rad_s must not be empty");
  for (std::size_t i = 0; i < n; ++i) {
    if (!positive(hw.max_joint_speed_rad_s[i])) {
      return Status::fail("hardware.safety.max_joint_speed_rad_s[" + std::to_string(i) + "] must be > 0");
    }
  }
  if (!positive(hw.max_force_l1_n)) return Status::fail("hardware.safety.max_force_l1_n must be > 0");
  if (!positive(hw.max_torque_l1_nm)) return Status::fail("hardware.safety.max_torque_l1_nm must be > 0");
  for (const auto& [key, v] :
       {std::pair{"joint_kp", &hw.joint_kp}, std::pair{"joint_kv", &hw.joint_kv},
        std::pair{"control_set_js_kp", &hw.control_set_js_kp}, std::pair{"control_set_js_kd", &hw.control_set_js_kd}}) {
    if (v->size() != n || !allFinite(*v)) {
      return Status::fail(std::string("hardware.gains.") + key + " must have " + std::to_string(n) +
                          " finite values (one per joint of safety.max_joint_speed_rad_s)");
    }
  }
  for (const auto& [key, v] :
       {std::pair{"cartesian_kp", &hw.cartesian_kp}, std::pair{"cartesian_kv", &hw.cartesian_kv}}) {
    if (v->size() != 6 || !allFinite(*v))
      return Status::fail(std::string("hardware.gains.") + key + " must have 6 finite values");
  }
  if (!positive(hw.joint_v_max_rad_s)) return Status::fail("hardware.gains.joint_v_max_rad_s must be > 0");
  if (!std::isfinite(hw.joint_priority)) return Status::fail("hardware.gains.joint_priority must be finite");
  if (!std::isfinite(hw.cartesian_priority)) return Status::fail("hardware.gains.cartesian_priority must be finite");
  if (!positive(hw.rotation_speed_rad_s)) return Status::fail("hardware.rotation_speed_rad_s must be > 0");
  if (!positive(hw.convergence_epsilon)) return Status::fail("hardware.convergence_epsilon must be > 0");
  return Status::ok();
}

Status validate(const DropOffPlace& place) {
  const std::string key = "drop_off." + place.name;
  if (place.name.empty()) return Status::fail("drop-off place name is empty");
  if (!place.X_W_EE.allFinite()) return Status::fail(key + " pose is not finite");
  const Eigen::Matrix3d R = place.X_W_EE.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0.0) {
    return Status::fail(key + " pose: the rotation is not a rotation");
  }
  if (!place.X_W_EE.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1))) {
    return Status::fail(key + " pose: the last row is not [0, 0, 0, 1]");
  }
  return Status::ok();
}

HybridAutomaton buildDropOffAutomaton(const DropOffParams& params, const DropOffPlace& place) {
  const Builder b(params);
  HybridAutomaton ha;
  ha.name = "drop_off_" + place.name;

  const HaController move = b.moveTo(place.X_W_EE);
  const HaController open = b.openHand();
  std::vector<std::pair<HaControlMode, std::vector<HaControlSwitch>>> seq;
  const auto exitTo = [](const std::string& name, const std::string& source, const std::string& target,
                         HaJumpCondition c) {
    HaControlSwitch s;
    s.name = name;
    s.source = source;
    s.target = target;
    s.conditions.push_back(std::move(c));
    return s;
  };
  if (params.raise_m > 0.0) {
    const HaController up = b.raise(params.raise_m);
    seq.emplace_back(b.mode("raise", {up}),
                     std::vector<HaControlSwitch>{exitTo("raised", "raise", "move_above", b.converged(up))});
  }
  seq.emplace_back(b.mode("move_above", {move}),
                   std::vector<HaControlSwitch>{exitTo("above_reached", "move_above", "open_hand", b.converged(move))});
  seq.emplace_back(b.mode("open_hand", {open}),
                   std::vector<HaControlSwitch>{
                       exitTo("hand_opened", "open_hand", "finished", Builder::elapsed(params.hand_open_time_s))});
  seq.emplace_back(b.mode("finished", {b.hold("hold_pose")}), std::vector<HaControlSwitch>{});

  ha.initial_mode = seq.front().first.name;
  for (auto& [mode, exits] : seq) {
    // Regular exits first, then the safety switches: the first active switch in file order
    // is taken, as in the Soma files the grasp planner writes.
    for (HaControlSwitch& s : exits) ha.switches.push_back(std::move(s));
    b.addSafetySwitches(ha, mode.name);
    ha.modes.push_back(std::move(mode));
  }
  ha.modes.push_back(b.safeMode());
  return ha;
}

}  // namespace ece::task
