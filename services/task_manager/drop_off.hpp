#pragma once
// The drop-off motions of the task manager (thesis Sec. 7.2.1: "for the Idle mode and
// Handover/Drop-off states, the Task manager generated an executable plan"): hybrid
// automata that carry what the hand holds to a place and let go of it. Two places: the tote
// (deliver) and the bin (Sec. 6.2.3: the hand grasped more than the order still needs, so
// all of it goes back into the pile).
//
// The automaton, written by the Soma conventions the grasp planner's automata share
// (common/hybrid_automaton/soma_conventions.hpp), so the same executor runs both:
//
//   raise        relative move up by raise_m (role cartesian_move, reference_frame world) -> raised,
//                or raise_timed_out after 3x its nominal duration + 1 s
//   home         joint move to home_joint_config_rad (role joint_move), when set         -> home_reached
//   move_above   Cartesian move to the place's absolute hand pose (role cartesian_move)  -> above_reached
//   open_hand    hand open (SoftHandController rows [-1, 0], valve_times [0, t])         -> hand_opened (ClockSensor)
//   return       joint move back to home_joint_config_rad, when set                      -> returned
//   finished     hold the joints (terminal: only safety switches leave it)
//   safety_stop  the safe mode (ControlSet role="safety"); every other mode has a joint
//                speed, force and torque switch to it
//
// raise is left out when raise_m is 0.

#include "common/core/result.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "common/hybrid_automaton/soma_conventions.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ece::task {

using SafeMode = soma::SafeMode;

// Where the hand lets go: X_W_EE, the hand pose above the place (TaskConfig: fingers down).
struct DropOffPlace {
  std::string name;  // "tote", "bin"
  Eigen::Matrix4d X_W_EE = Eigen::Matrix4d::Identity();
};

struct DropOffParams {
  // The arm's controllers, gains and safety limits (YAML hardware:). The defaults are the
  // grasp planner's: both write their automata with the same conventions, and the arm's
  // values in the two config files must agree, since both automata run on the same arm.
  soma::Conventions hardware;
  double raise_m = 0.10;          // first straight up out of the bin (0: no raise mode)
  double move_speed_m_s = 0.2;    // v_max of the moves
  double hand_open_time_s = 1.5;  // valve_times of the open, and how long open_hand lasts
  // The arm's home (one value per arm joint; empty: no home moves). Through home, the
  // Cartesian move to the place starts from a known configuration whatever the grasp left,
  // and the next grasp starts from home too. A Cartesian move from the grasp's end (palm up)
  // could end on an IK branch whose way back runs into the joint limits.
  std::vector<double> home_joint_config_rad{0, -0.3, 0, -2.2, 0, 1.9, 0.785};
  double home_tolerance_rad = 0.05;  // home_reached / returned within this of home in every joint
};

// The first out-of-range value, by its config key ("drop_off.hand_open_time_s must be > 0").
Status validate(const DropOffParams& params);
Status validate(const DropOffPlace& place);

// The automaton "drop_off_<place.name>" (see the top of this file). The result passes
// ece::validate() for any params and place that pass validate() above.
HybridAutomaton buildDropOffAutomaton(const DropOffParams& params, const DropOffPlace& place);

// The automaton "retreat": raise and home as above, then finished; the hand stays as it is.
// After a grasp that held nothing, the arm leaves the bin this way before the next grasp,
// whose first mode is an unchecked joint move to home (from the bin, it swept through a wall).
// With raise_m 0 and no home it is finished alone, and the task manager runs none.
HybridAutomaton buildRetreatAutomaton(const DropOffParams& params);

}  // namespace ece::task
