#pragma once
// Domain HybridAutomaton (Henzinger 2000; thesis Sec. 6.2.2 "Generating the executable
// strategy" and Sec. 7.2.4): control modes are sets of controllers running together,
// control switches move between modes when all their jump conditions hold. Safety
// switches lead from every working mode to the safe mode and fire on hardware limits
// (Sec. 7.2.3).
//
// Plain C++/Eigen, no DDS. The grasp planner builds one, the contingency executor runs
// one, and toXml()/fromXml() speak the hybrid-automaton XML of the Soma system
// (tu-rbo/hybrid-automaton-library), so a partner's existing manager can run our plans:
//
//   <HybridAutomaton name=".." current_control_mode="..">
//     <ControlMode name=".."><ControlSet type=".." name=".."><Controller type name .../></ControlSet></ControlMode>
//     <ControlSwitch name source target><JumpCondition jump_criterion epsilon negate ...>
//       <Sensor type frame_id reference_frame frame/></JumpCondition></ControlSwitch>
//   </HybridAutomaton>
//
// Matrices are written as "[r,c]a,b;c,d" (rows separated by ';', columns by ',').
// What a jump condition means is defined once, in evaluator.hpp.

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
  // ControlSet matrix attributes, e.g. NakamuraControlSet's js_kp / js_kd.
  std::map<std::string, Eigen::MatrixXd> control_set_matrices;
  // The safe mode that safety switches lead to. XML: role="safety" on its ControlSet, an
  // attribute the Soma library keeps when it writes the automaton back (it drops unknown
  // ControlSwitch attributes), so safety survives a round trip through a Soma manager.
  bool is_safe = false;

  const HaController* findController(const std::string& controller_name) const;
};

// The criteria of the Soma JumpCondition ("jump_criterion" attribute); their exact
// meaning is in evaluator.hpp.
enum class JumpCriterion {
  kNormL1,            // "NORM_L1"
  kNormL2,            // "NORM_L2"
  kNormLInf,          // "NORM_L_INF"
  kNormRotation,      // "NORM_ROTATION"
  kNormTransform,     // "NORM_TRANSFORM", weights [rotation, translation]
  kThreshUpperBound,  // "THRESH_UPPER_BOUND", per component
  kThreshLowerBound,  // "THRESH_LOWER_BOUND", per component
};
const char* toString(JumpCriterion criterion);
std::optional<JumpCriterion> jumpCriterionFromString(const std::string& name);

// One condition of a switch. A condition either compares a sensor with `goal`, or, when
// `controller` names a controller of the source mode, with that controller's goal
// (convergence, e.g. "the Cartesian move reached its goal").
struct HaJumpCondition {
  std::string sensor_type;   // "ForceTorqueSensor", "JointVelocitySensor", "ClockSensor", ...
  std::string sensor_frame;  // Sensor frame_id attribute; "" = none (the sensor's default)
  // FramePoseSensor reference_frame: "world" = relative values are world-frame
  // displacements (X X_entry^-1); "" or "EE" = in the entry end-effector frame.
  std::string sensor_reference_frame;
  // ForceTorqueSensor `frame`: a 4x4 transform the wrench is re-expressed in (its rotation's
  // columns are the directions the components measure); 0x0 = identity (not written).
  Eigen::MatrixXd sensor_transform;
  JumpCriterion criterion = JumpCriterion::kThreshUpperBound;
  Eigen::MatrixXd goal;           // 0x0 when `controller` supplies it
  bool goal_is_relative = false;  // goal relative to the sensor value when the mode started
  std::string controller;         // "" unless the condition tests a controller's goal
  Eigen::MatrixXd norm_weights;   // 0x0 = all ones
  double epsilon = 0.0;
  bool negate = false;
};

struct HaControlSwitch {
  std::string name;
  std::string source;                       // mode name
  std::string target;                       // mode name
  std::vector<HaJumpCondition> conditions;  // all must hold
  bool is_safety = false;                   // leads to the safe mode (HaControlMode::is_safe)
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
// controller of the source mode, finite matrices, epsilon >= 0, a switch is a safety
// switch exactly when its target is a safe mode, ForceTorqueSensor frames the library
// supports).
Status validate(const HybridAutomaton& ha);

// Soma matrix text "[r,c]a,b;c,d" <-> Eigen. Numbers are written in shortest round-trip
// form, so toXml(fromXml(x)) reproduces every value exactly.
std::string formatMatrix(const Eigen::MatrixXd& m);
std::optional<Eigen::MatrixXd> parseMatrix(const std::string& text);

// Soma XML export, with the Soma element and attribute names only; the one addition is
// role="safety" on the safe mode's ControlSet (and the controllers' role attributes).
std::string toXml(const HybridAutomaton& ha);

// The automaton, or what is wrong and where. Switches into a safe mode are safety switches.
Result<HybridAutomaton> fromXml(const std::string& xml);

}  // namespace ece
