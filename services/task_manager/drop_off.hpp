#pragma once
// The drop-off motions of the task manager (thesis Sec. 7.2.1: "for the Idle mode and
// Handover/Drop-off states, the Task manager generated an executable plan"): hybrid
// automata that carry what the hand holds to a place and let go of it. Two places: the tote
// (deliver) and the bin (Sec. 6.2.3: the hand grasped more than the order still needs, so
// all of it goes back into the pile).
//
// The automaton, in the controller classes and roles the grasp planner writes
// (services/grasp_planner/README.md "Hybrid automaton"), so the same executor runs both:
//
//   raise        relative move up by raise_m (role guarded_move, reference_frame world)  -> raised
//   move_above   Cartesian move to the place's absolute hand pose (role cartesian_move)  -> above_reached
//   open_hand    hand open (SoftHandController rows [-1, 0], valve_times [0, t])         -> hand_opened (ClockSensor)
//   finished     hold the joints (terminal: only safety switches leave it)
//   safety_stop  the safe mode (ControlSet role="safety"); every other mode has a joint
//                speed, force and torque switch to it
//
// raise is left out when raise_m is 0.

#include "common/core/result.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ece::task {

enum class SafeMode { kHold, kGravityCompensation };

// The hardware values a Soma manager needs in every controller. Defaults are the grasp
// planner's (config/hardware.yaml there, hatools' gains, Soma's safety limits): keep the two
// files in agreement, since both automata run on the same arm.
struct HardwareParams {
  std::string cartesian_move = "InterpolatedHTransformController";
  std::string hand = "SoftHandController";  // or SimpleRBOHandController
  int hand_valves = 6;
  std::string hold = "InterpolatedJointController";
  std::string control_set = "NakamuraControlSet";
  std::string operational_frame = "EE";
  std::vector<double> joint_kp = {300, 200, 150, 20, 10, 10, 10};
  std::vector<double> joint_kv = {2, 4, 2, 0.8, 0.2, 0.2, 0.02};
  double joint_v_max_rad_s = 0.2;
  std::vector<double> cartesian_kp = {0, 0, 0, 0, 0, 0};
  std::vector<double> cartesian_kv = {10, 10, 10, 10, 10, 10};
  std::vector<double> control_set_js_kp = {300, 200, 150, 20, 10, 10, 10};
  std::vector<double> control_set_js_kd = {2, 4, 2, 0.8, 0.2, 0.2, 0.02};
  double joint_priority = 0.0;
  double cartesian_priority = 1.0;
  double rotation_speed_rad_s = 0.5;
  double convergence_epsilon = 0.005;  // NORM_TRANSFORM with weights [0.1, 1]: 5 mm or 0.05 rad
  // Safety switches (Sec. 7.2.3); the joint count of the hold controllers is this list's length.
  std::vector<double> max_joint_speed_rad_s = {3, 3, 3, 3, 3, 3, 4};
  double max_force_l1_n = 35.0;
  double max_torque_l1_nm = 2.0;
  SafeMode safe_mode = SafeMode::kHold;
};

// Where the hand lets go: X_W_EE, the hand pose above the place (palm down by default).
struct DropOffPlace {
  std::string name;  // "tote", "bin"
  Eigen::Matrix4d X_W_EE = Eigen::Matrix4d::Identity();
};

struct DropOffParams {
  HardwareParams hardware;
  double raise_m = 0.10;          // first straight up out of the bin (0: no raise mode)
  double move_speed_m_s = 0.2;    // v_max of the moves
  double hand_open_time_s = 1.5;  // valve_times of the open, and how long open_hand lasts
};

// The first out-of-range value, by its config key ("drop_off.hand_open_time_s must be > 0").
Status validate(const DropOffParams& params);
Status validate(const DropOffPlace& place);

// The automaton "drop_off_<place.name>" (see the top of this file). The result passes
// ece::validate() for any params and place that pass validate() above.
HybridAutomaton buildDropOffAutomaton(const DropOffParams& params, const DropOffPlace& place);

}  // namespace ece::task
