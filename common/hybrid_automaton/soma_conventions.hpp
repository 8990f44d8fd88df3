#pragma once
// How our hybrid automata are written for a Soma HA manager (tu-rbo/hybrid-automaton-library
// and hatools): the controller classes, gains and safety limits of the arm, and the writer
// of the controllers, conditions, modes, safety switches (Sec. 7.2.3) and safe mode every
// automaton shares. The grasp planner's grasps and the task manager's drop-offs run on the
// same arm through the same executor, so both are written here, once; the YAML sections
// (controllers:, gains:, safety:) and their checks are shared for the same reason.

#include "common/core/result.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace ece::soma {

// What the safety switches lead to. Soma's SafetyMode is gravity compensation (an empty
// rxControlSet); we default to holding the joints, because the arms we target include
// position-controlled ones (UR5, the simulator) that have no gravity compensation, and a
// hand full of objects sinks under a gravity compensation that knows only the arm's model.
enum class SafeMode { kHold, kGravityCompensation };

struct SafetyLimits {
  // Soma defaults; the joint count of every joint-space matrix is this list's length.
  std::vector<double> max_joint_speed_rad_s = {3, 3, 3, 3, 3, 3, 4};
  double max_force_l1_n = 35.0;
  double max_torque_l1_nm = 2.0;
  SafeMode safe_mode = SafeMode::kHold;  // YAML: hold | gravity_compensation
};

// Controller class names written into the XML (what the executing manager instantiates).
// The hand types are the ones a Soma robot registers; each has its own goal format.
struct ControllerTypes {
  std::string joint_move = "InterpolatedJointController";
  std::string cartesian_move = "InterpolatedHTransformController";
  std::string guarded_move = "InterpolatedHTransformController";
  std::string slide = "ForceHTransformController";
  std::string hand = "SoftHandController";  // or SimpleRBOHandController
  std::string hold = "InterpolatedJointController";
  std::string control_set = "NakamuraControlSet";
  int hand_valves = 6;  // SoftHandController: one goal / valve_times row per valve
};

// The gains and limits every Soma controller reads (missing ones make it warn and run with
// empty gains). Defaults: hatools' (the Soma Python tools) for a 7-joint arm.
struct ControllerGains {
  std::vector<double> joint_kp = {300, 200, 150, 20, 10, 10, 10};
  std::vector<double> joint_kv = {2, 4, 2, 0.8, 0.2, 0.2, 0.02};
  double joint_v_max_rad_s = 0.2;
  std::vector<double> cartesian_kp = {0, 0, 0, 0, 0, 0};
  std::vector<double> cartesian_kv = {10, 10, 10, 10, 10, 10};
  std::vector<double> control_set_js_kp = {300, 200, 150, 20, 10, 10, 10};  // NakamuraControlSet
  std::vector<double> control_set_js_kd = {2, 4, 2, 0.8, 0.2, 0.2, 0.02};
  double joint_priority = 0.0;
  double cartesian_priority = 1.0;
};

struct Conventions {
  ControllerTypes controllers;
  ControllerGains gains;
  SafetyLimits safety;
  std::string operational_frame = "EE";
  double rotation_speed_rad_s = 0.5;   // angular v_max of task-space moves
  double convergence_epsilon = 0.005;  // NORM_TRANSFORM with weights [0.1, 1]: 5 mm or 0.05 rad
};

// Where a caller keeps the values in its file, for the error messages: the controllers:,
// gains: and safety: sections under `prefix` ("" = top level), and the full key paths of the
// three single values (the grasp planner keeps two of them in its strategy: section).
struct KeyPaths {
  std::string prefix;
  std::string operational_frame;
  std::string rotation_speed_rad_s;
  std::string convergence_epsilon;

  static KeyPaths under(const std::string& prefix);  // all of them directly under prefix
};

// parent's controllers:, gains: and safety: sections (each optional, a map when present)
// into the given structs; keys not in the file keep their values. Throws ece::Error naming
// the key path under `prefix` ("hardware.safety.safe_mode: ...").
void readSections(const YAML::Node& parent, const std::string& prefix, ControllerTypes* controllers,
                  ControllerGains* gains, SafetyLimits* safety);

// The first out-of-range value, by its key path ("hardware.gains.joint_kv[3] must be >= 0").
Status validate(const Conventions& c, const KeyPaths& keys);

// A std::vector as a column matrix (gains, goals).
Eigen::MatrixXd columnOf(const std::vector<double>& v);

// One mode of an automaton as it is built, with its regular exits (switches whose source
// is the mode); Writer::finish() adds the safety switches and the safe mode.
struct Exit {
  std::string name;
  std::string target;
  HaJumpCondition condition;
};
struct Step {
  HaControlMode mode;
  std::vector<Exit> exits;
};

// Writes controllers, conditions and modes in the Soma conventions. Each controller gets
// every parameter a Soma controller reads (kp, kv, v_max, a_max, completion_times,
// reinterpolation, priority; empty matrices = the manager's default) and a role attribute
// that says what it does, for executors that do not know the Soma class names (the Soma
// library keeps it as an extra argument).
class Writer {
 public:
  explicit Writer(Conventions c) : c_(std::move(c)) {}

  const Conventions& conventions() const { return c_; }
  std::size_t joints() const { return c_.safety.max_joint_speed_rad_s.size(); }

  // The base parameters only.
  static HaController controller(const std::string& name, const std::string& type, const std::string& role,
                                 double priority);
  // Joint space: the joint gains, v_max joint_v_max_rad_s per joint, cubic; no goal.
  HaController jointController(const std::string& name, const std::string& type, const std::string& role) const;
  // Task space of the operational frame: v_max is [linear v_m_s, angular rotation_speed]; no goal.
  HaController taskController(const std::string& name, const std::string& type, const std::string& role,
                              double v_m_s) const;
  // Cubic Cartesian move to the absolute world pose X_goal (controllers.cartesian_move, role cartesian_move).
  HaController cartesianMove(const std::string& name, const Eigen::Matrix4d& X_goal, double v_m_s) const;
  // Straight linear move by the world displacement t_W from where the mode starts
  // (X_goal = [I, t] X_entry: a relative goal in reference_frame world), role guarded_move:
  // a move into contact, which the executor guards.
  HaController guardedMove(const std::string& name, const std::string& type, const Eigen::Vector3d& t_W,
                           double v_m_s) const;
  // The same move with role cartesian_move: a move out of contact (lift, raise), unguarded.
  HaController relativeMove(const std::string& name, const std::string& type, const Eigen::Vector3d& t_W,
                            double v_m_s) const;
  // The hand: SoftHandController (goal rows [1, 0] inflate, [-1, 0] vent; valve_times rows
  // [0, valve_time_s]) or SimpleRBOHandController (goal [1] closed, [0] open).
  HaController hand(const std::string& name, bool close, double valve_time_s) const;
  // Hold the joints where the mode started (controllers.hold, role hold).
  HaController hold(const std::string& name) const;
  // Joint move to the absolute arm configuration q (one value per arm joint), role joint_move.
  HaController jointMove(const std::string& name, const std::string& type, const std::vector<double>& q) const;

  // Controller c reached its pose goal (FramePoseSensor of the operational frame, in c's
  // reference_frame, NORM_TRANSFORM weights [rotation, translation] = [0.1, 1]); a relative
  // goal is compared with the pose relative to the mode's start.
  HaJumpCondition converged(const HaController& c) const;
  // `seconds` since the mode started (ClockSensor).
  static HaJumpCondition elapsed(double seconds);
  // Joint move c is within tolerance_rad of its goal in every joint (NORM_L_INF).
  static HaJumpCondition atJoints(const HaController& c, double tolerance_rad);

  // The control set's js_kp / js_kd for the Nakamura control sets (the others read none).
  std::map<std::string, Eigen::MatrixXd> controlSetGains() const;
  HaControlMode mode(const std::string& name, std::vector<HaController> controllers) const;

  // The automaton from its steps, first step initial: each mode's regular exits, then one
  // safety switch per hardware limit into the safe mode (separate switches, because a
  // switch's conditions are ANDed; after the exits, since the first active switch in file
  // order is taken, as in the Soma files), then the safe mode itself.
  void finish(HybridAutomaton& ha, std::vector<Step> steps) const;

  static constexpr const char* kSafeMode = "safety_stop";

 private:
  void addSafetySwitches(HybridAutomaton& ha, const std::string& source) const;
  HaControlMode safeMode() const;

  Conventions c_;
};

}  // namespace ece::soma
