#pragma once
// Domain HybridAutomaton (Henzinger 2000; thesis Sec. 6.2.2 "Generating the executable
// strategy" and Sec. 7.2.4): control modes are sets of controllers running together,
// control switches move between modes when all their jump conditions hold. Safety
// switches (is_safety) lead from every working mode to a safe mode and fire on
// hardware limits (Sec. 7.2.3).
//
// Plain C++/Eigen, no DDS. The grasp planner builds one, the contingency executor runs
// one, and toXml()/fromXml() speak the hybrid-automaton XML of the Soma system
// (tu-rbo/hybrid-automaton-library), so a partner's existing manager can run our plans:
//
//   <HybridAutomaton name=".." current_control_mode="..">
//     <ControlMode name=".."><ControlSet type=".." name=".."><Controller type name .../></ControlSet></ControlMode>
//     <ControlSwitch name source target><JumpCondition jump_criterion epsilon negate ...>
//       <Sensor type frame_id/></JumpCondition></ControlSwitch>
//   </HybridAutomaton>
//
// Matrices are written as "[r,c]a,b;c,d" (rows separated by ';', columns by ',').

#include "common/core/result.hpp"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ece {

// One continuous controller. `type` is the controller class the executing manager
// instantiates (e.g. "InterpolatedHTransformController"); scalar and matrix parameters
// are written as XML attributes with their names unchanged.
struct HaController {
  std::string name;
  std::string type;
  Eigen::MatrixXd goal;  // 0x0 when the controller has no goal
  bool goal_is_relative = false;
  std::map<std::string, double> parameters;         // e.g. priority, desired_min_force
  std::map<std::string, Eigen::MatrixXd> matrices;  // e.g. kp, kv, v_max, force_gradient
  std::map<std::string, std::string> attributes;    // e.g. operational_frame, interpolation_type
};

// A control mode: one ControlSet of controllers that run in parallel.
struct HaControlMode {
  std::string name;
  std::string control_set_type = "rxControlSet";
  std::string control_set_name = "default";
  std::vector<HaController> controllers;

  const HaController* findController(const std::string& controller_name) const;
};

// The criteria of the Soma JumpCondition ("jump_criterion" attribute).
enum class JumpCriterion {
  kNormL1,         // "NORM_L1":   ||w .* (sensor - goal)||_1 < epsilon
  kNormL2,         // "NORM_L2":   ||w .* (sensor - goal)||_2 < epsilon
  kNormLInf,       // "NORM_L_INF": max_i |w_i (sensor_i - goal_i)| < epsilon
  kNormRotation,   // "NORM_ROTATION": rotation angle between sensor and goal < epsilon
  kNormTransform,  // "NORM_TRANSFORM": w0 * |translation error| + w1 * |rotation angle| < epsilon
  // Thresholds compare the weighted projection: w . sensor > w . goal (resp. <). With a
  // one-hot w this is Soma's one-component test; with a unit direction u as w it is the
  // sensor value along u (a contact force against a wall at any yaw).
  kThreshUpperBound,  // "THRESH_UPPER_BOUND"
  kThreshLowerBound,  // "THRESH_LOWER_BOUND"
};
// norm_weights of 0x0 mean all ones; negate inverts the whole condition.
const char* toString(JumpCriterion criterion);
std::optional<JumpCriterion> jumpCriterionFromString(const std::string& name);

// One condition of a switch. A condition either compares a sensor with `goal`, or, when
// `controller` names a controller of the source mode, with that controller's goal
// (convergence, e.g. "the Cartesian move reached its goal").
struct HaJumpCondition {
  std::string sensor_type;   // "ForceTorqueSensor", "JointVelocitySensor", "ClockSensor", ...
  std::string sensor_frame;  // Sensor frame_id attribute; "" = none
  JumpCriterion criterion = JumpCriterion::kThreshUpperBound;
  Eigen::MatrixXd goal;           // 0x0 when `controller` supplies it
  bool goal_is_relative = false;  // goal relative to the sensor value when the mode started
  std::string controller;         // "" unless the condition tests a controller's goal
  Eigen::MatrixXd norm_weights;   // 0x0 = all ones
  double epsilon = 0.0;
  bool negate = false;
};

// The semantics above, executable: whether condition `c` holds for a sensor reading
// `sensor` (a column vector, or a 4x4 pose for NORM_ROTATION / NORM_TRANSFORM) against
// `goal` (c.goal, or the referenced controller's goal, already made absolute by the caller
// when goal_is_relative). nullopt when the shapes do not fit the criterion.
std::optional<bool> conditionHolds(const HaJumpCondition& c, const Eigen::MatrixXd& sensor,
                                   const Eigen::MatrixXd& goal);

struct HaControlSwitch {
  std::string name;
  std::string source;                       // mode name
  std::string target;                       // mode name
  std::vector<HaJumpCondition> conditions;  // all must hold
  bool is_safety = false;                   // leads to the safe mode on a limit breach
};

struct HybridAutomaton {
  std::string name;
  std::string initial_mode;  // XML: current_control_mode
  std::vector<HaControlMode> modes;
  std::vector<HaControlSwitch> switches;

  const HaControlMode* findMode(const std::string& mode_name) const;
  // Switches leaving `mode_name`, in declaration order.
  std::vector<const HaControlSwitch*> switchesFrom(const std::string& mode_name) const;
  // Modes without outgoing switches (where the automaton comes to rest).
  std::vector<std::string> terminalModes() const;
};

// Ok when well-formed, else the first problem naming the field (unique non-empty mode
// names, initial mode exists, switch endpoints exist, condition controller refers to a
// controller of the source mode, finite matrices, epsilon >= 0).
Status validate(const HybridAutomaton& ha);

// Soma matrix text "[r,c]a,b;c,d" <-> Eigen. Numbers are written in shortest round-trip
// form, so toXml(fromXml(x)) reproduces every value exactly.
std::string formatMatrix(const Eigen::MatrixXd& m);
std::optional<Eigen::MatrixXd> parseMatrix(const std::string& text);

// Soma XML export. Safety switches carry the extra attribute is_safety="1" (unknown
// attributes are ignored by the Soma deserializer); everything else uses the Soma names.
std::string toXml(const HybridAutomaton& ha);

// The automaton, or what is wrong and where.
Result<HybridAutomaton> fromXml(const std::string& xml);

}  // namespace ece
