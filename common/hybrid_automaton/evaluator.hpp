#pragma once
// What a jump condition means: the semantics of tu-rbo's hybrid-automaton-library (the
// Soma HA manager), executable. One piece of code answers "does this switch fire now?" for
// the tests, the contingency executor and anyone reading our XML, and it answers the way
// the library's JumpCondition::isActive() does:
//
//   value v  = the sensor's current value, or, with goal_is_relative, its value relative
//              to the one captured when the mode was entered (Sensor::initialize)
//   goal  g  = the condition's goal, or the named controller's goal as written
//   holds    = criterion(v, g) <= epsilon        (negate: criterion(v, g) > epsilon)
//
// Criteria (w = norm_weights; 0x0 means all ones, shaped like v):
//   NORM_L1             sum_ij w_ij |v_ij - g_ij|
//   NORM_L2             sqrt(sum_ij w_ij |v_ij - g_ij|^2)      (w is not squared)
//   NORM_L_INF          max(0, max_ij w_ij |v_ij - g_ij|)
//   NORM_ROTATION       angle of v^-1 g (3x3 rotations)
//   NORM_TRANSFORM      w_0 * angle(R_v^-1 R_g) + w_1 * |t_v - t_g| (4x4 poses); w other
//                       than 2x1 is replaced by [0.1, 1]: weights are [rotation, translation]
//   THRESH_UPPER_BOUND  max(0, max_ij w_ij (g_ij - v_ij)): with epsilon 0 and w >= 0, every
//                       weighted component is at least its goal (a mask, not a projection)
//   THRESH_LOWER_BOUND  max(0, max_ij w_ij (v_ij - g_ij)): every weighted component at most
//                       its goal
//
// Sensors (what the library's Sensor classes return from ha::System):
//   ClockSensor               [t] (1x1); relative: t - t_entry
//   JointConfigurationSensor  q (n x 1); relative: q - q_entry
//   JointVelocitySensor       qdot (n x 1); relative: qdot - qdot_entry
//   ForceTorqueSensor         the wrench (6x1) re-expressed: frame_id "world" first turns
//                             the measured (EE-frame) wrench into the world frame, then the
//                             optional 4x4 `frame` re-expresses it in that frame (force
//                             R^T f; torque R^T (m - p x f')); relative: value - value_entry
//   FramePoseSensor           the 4x4 pose of frame_id (default EE); relative with
//                             reference_frame "world": X X_entry^-1, otherwise (EE, the
//                             library's default) X_entry^-1 X
//   FrameOrientationSensor    the 3x3 rotation of frame_id; relative: R_entry^-1 R
//   FrameDisplacementSensor   the position (3x1) of frame_id; relative: the position in the
//                             entry frame, (X_entry^-1 X) translation
//
// Where the library would read out of bounds or throw (shape mismatches), this returns an
// error naming the condition's sensor and shapes instead.

#include "common/core/result.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace ece {

// What the robot reports at one instant: the quantities ha::System hands to sensors.
struct HaReadings {
  double time_s = 0.0;
  Eigen::VectorXd joint_positions;   // [rad]
  Eigen::VectorXd joint_velocities;  // [rad/s]
  // X_W_EE, the end-effector ("EE", the operational frame) in the world frame.
  Eigen::Matrix4d ee_pose = Eigen::Matrix4d::Identity();
  // Other frames a FramePoseSensor may name, in the world frame ("world" is the identity).
  std::map<std::string, Eigen::Matrix4d> frames;
  // The F/T measurement [N, N m], expressed in the EE frame: the wrench the environment
  // exerts on the hand (pressing down on a table reads +z in the world frame).
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
};

// Sensor::getCurrentValue of the condition's sensor.
Result<Eigen::MatrixXd> sensorValue(const HaJumpCondition& c, const HaReadings& r);

// Sensor::getRelativeCurrentValue, given the readings when the mode was entered.
Result<Eigen::MatrixXd> relativeSensorValue(const HaJumpCondition& c, const HaReadings& at_entry,
                                            const HaReadings& now);

// JumpCondition::_computeJumpCriterion of value `v` against goal `g`.
Result<double> criterionValue(const HaJumpCondition& c, const Eigen::MatrixXd& v, const Eigen::MatrixXd& g);

// JumpCondition::isActive: whether `c` holds now, with `goal` being c.goal or the named
// controller's goal (HaModeMonitor resolves it). An empty goal never holds (the library
// returns false and waits for one).
Result<bool> conditionHolds(const HaJumpCondition& c, const Eigen::MatrixXd& goal, const HaReadings& at_entry,
                            const HaReadings& now);

// One control mode being executed: entered with the readings at entry (the library's
// _activateCurrentControlMode), then asked at every control step which switch fires.
class HaModeMonitor {
 public:
  // Fails when `mode` is not a mode of `ha`; `ha` must outlive the monitor.
  static Result<HaModeMonitor> enter(const HybridAutomaton& ha, const std::string& mode, const HaReadings& at_entry);

  // The first switch leaving the mode, in declaration order, whose conditions all hold
  // (HybridAutomaton::step); nullptr when none does. An error names the switch and the
  // condition that cannot be evaluated.
  Result<const HaControlSwitch*> firstActive(const HaReadings& now) const;

  // What the conditions of `sw` (a switch of this mode) measure now, for the reason a
  // switch fired: "ForceTorqueSensor NORM_L1 52.1 > 49.5" per condition, "; "-separated.
  std::string measured(const HaControlSwitch& sw, const HaReadings& now) const;

  const HaControlMode& mode() const { return *mode_; }
  const HaReadings& entry() const { return entry_; }

 private:
  HaModeMonitor(const HaControlMode& mode, std::vector<const HaControlSwitch*> switches, HaReadings entry);
  const Eigen::MatrixXd* goalOf(const HaJumpCondition& c) const;  // nullptr: its controller is not in the mode

  const HaControlMode* mode_;
  HaReadings entry_;
  std::vector<const HaControlSwitch*> switches_;
};

}  // namespace ece
