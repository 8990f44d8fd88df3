#pragma once
// Configuration of the grasp planner: the hardware / application parameters of
// config/hardware.yaml (Sec. 6.1.3, 6.1.4, 6.2.3, 7.2.3) and, with the grasp-success model
// of config/grasp_model.yaml, the whole PlannerConfig. Every hardware key is optional; the
// defaults below are the thesis and Soma values (README.md "Hybrid automaton").

#include "common/core/result.hpp"
#include "common/hybrid_automaton/soma_conventions.hpp"
#include "common/robot/robot_setup.hpp"
#include "services/grasp_planner/grasp_model.hpp"

#include <memory>
#include <string>
#include <vector>

namespace ece::grasp {

struct StrategyParams {
  double hand_speed_m_s = 0.1;         // |v_hand|, Sec. 6.1.3
  double heavy_hand_speed_m_s = 0.25;  // Sec. 6.1.4, heavy objects
  double grasp_force_n = 17.0;         // F_grasp, Sec. 6.1.3
  double heavy_grasp_force_n = 25.0;   // Sec. 6.1.4, heavy objects
  double slide_distance_m = 0.30;      // Sec. 6.1.3
  double finger_slope_deg = 15.0;      // theta, Sec. 6.1.3
  double finger_slope_bin_deg = 30.0;  // theta in a bin, Sec. 6.2.3
  double contact_force_n = 5.0;        // guarded descent stops on this support reaction
  double slide_press_force_n = 3.0;    // normal force kept while sliding
  double slide_press_tolerance_n = 1.0;  // the slide keeps the press force within +- this
  double slide_force_gradient_m = 0.005;  // ForceHTransformController step along the press direction
  double approach_height_m = 0.10;     // pre-approach height above the support surface
  double approach_above_m = 0.20;      // first waypoint this far above the pre-approach pose; 0 = none
  double approach_standoff_m = 0.05;   // horizontal gap between hand and pile at touch-down
  double descent_overshoot_m = 0.05;   // guarded move target below the surface
  double wall_overshoot_m = 0.02;      // slide target beyond a wall, so F_grasp can fire
  double edge_overhang_m = 0.03;       // how far a flat object is pushed over an edge
  double connect_pile_retreat_m = 0.10;
  double hand_close_time_s = 2.0;
  double wrist_pitch_deg = 15.0;  // wrist roll of wall/corner grasps (Sec. 7.2.4, 7.3.3)
  double lift_height_m = 0.15;
  double rotation_speed_rad_s = 0.5;   // soma::Conventions::rotation_speed_rad_s
  double convergence_epsilon = 0.005;  // pose convergence (NORM_TRANSFORM) threshold
};

// The safety limits, controller classes and gains of the arm, and what the safety switches
// lead to: the Soma conventions the task manager's automata share
// (common/hybrid_automaton/soma_conventions.hpp; YAML sections controllers:, gains:, safety:).
using SafeMode = soma::SafeMode;
using SafetyLimits = soma::SafetyLimits;
using ControllerTypes = soma::ControllerTypes;
using ControllerGains = soma::ControllerGains;

// Motion feasibility (requests with check_motion, Sec. 7.2.3's "motion feasibility" of the
// Soma GUI). Not in the thesis: our model of the question. The hand is a box translating in
// x, y, z with the strategy's orientation held fixed; the graph's support surfaces and walls
// are slabs it must not penetrate (piles and objects are not obstacles: the hand pushes into
// granular piles and cages single objects by design).
struct MotionCheckParams {
  double hand_length_m = 0.16;          // box along the fingers (hand x)
  double hand_width_m = 0.10;           // across the palm (hand y)
  double hand_thickness_m = 0.05;       // along the palm normal (hand z)
  double wall_height_m = 0.30;          // walls whose graph node has no height_m
  double slab_thickness_m = 0.05;       // depth of the surface / wall slabs
  double approach_clearance_m = 0.02;   // approach goal: this far above the touch-down point
  double contact_gap_m = 0.002;         // slide: hand this far above the surface (< contact_tolerance_m)
  double contact_tolerance_m = 0.01;    // the motion planner's contact distance
  double slide_step_m = 0.005;          // resolution of the straight-slide sweep
  std::string planner = "rrt_connect";  // any motion_planner planner; belief planners use the sigmas
  std::string arm_planner = "rrt_connect";  // with an arm: its approach in joint space, home to the first pose
  double time_limit_s = 2.0;            // per phase
  int particles = 1;
  double sigma_init_m = 0.0;
  double sigma_motion_m = 0.0;
  double server_wait_s = 0.5;  // how long the process looks for a motion_planner
};

// The arm that will execute the strategies (optional, `arm:`): a strategy whose hand poses
// (above, pre-approach, touch-down, end of push and slide, lift) inverse kinematics cannot
// reach within the joint limits, from `seed_rad` and then pose to pose, is dropped with the
// pose and the miss, or the link that comes too close to a wall or the support (details in
// GraspPlanner::armCheck); with check_motion the motion planner plans the joint move to the
// first pose (motion_check.arm_planner).
struct ArmReach {
  std::shared_ptr<const robot::RobotSetup> robot;  // null: no check
  std::string urdf;                                // its URDF text, for the motion planner's requests
  std::vector<double> seed_rad;                    // IK start (the arm's home); empty = zeros
  double position_tolerance_m = 0.005;
  double orientation_tolerance_rad = 0.05;
  double clearance_m = 0.003;  // the arm (and the hand in free space) stays this far from every wall and support
  double path_step_m = 0.02;  // the hand's path is checked at this spacing
  int ik_attempts = 16;        // IK starts for the first pose: the seed, then random ones

  // The home as a whole configuration (robot's dof): seed_rad, or zeros when it is empty.
  Eigen::VectorXd home() const;
};

struct HardwareConfig {
  StrategyParams strategy;
  MotionCheckParams motion_check;
  SafetyLimits safety;
  ControllerTypes controllers;
  ControllerGains gains;
  ArmReach arm;
  std::vector<double> home_joint_config_rad;  // empty: no joint move to a home pose first
  double wall_clearance_m = 0.05;             // epsilon of the geometric feasibility filter
  std::string operational_frame = "EE";
  std::string force_frame = "world";  // ForceTorqueSensor frame_id of contact conditions: world or EE
};

struct PlannerConfig {
  GraspModel model;
  HardwareConfig hardware;
};

// Both YAML files; the error names the file and key ("hw.yaml: strategy.grasp_force_n must be > 0").
// arm_yaml_path (optional): a file whose arm: section replaces the hardware file's (the
// robot cell's, e.g. deploy/cell/grasp_arm.yaml).
Result<PlannerConfig> loadPlannerConfig(const std::string& model_yaml_path, const std::string& hardware_yaml_path,
                                        const std::string& arm_yaml_path = "");
Result<HardwareConfig> parseHardwareConfig(const std::string& yaml_text, const std::string& source_name = "<string>");
// The first out-of-range value, by key ("strategy.grasp_force_n must be > 0").
Status validate(const HardwareConfig& hw);
// What the automaton writer needs of hw (its controllers, gains, safety, operational_frame
// and the strategy's rotation speed and convergence epsilon).
soma::Conventions somaConventions(const HardwareConfig& hw);

}  // namespace ece::grasp
