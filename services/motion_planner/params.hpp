#pragma once
// Planner parameters. Names follow thesis Table 3.1 where the thesis has them; the rest
// are implementation choices documented in README.md.
#include <Eigen/Core>

#include <string>

namespace ece::motion_planner {

struct PlannerParams {
  // --- Table 3.1 ---
  int particles = 20;               // N
  double delta_step = 0.05;         // delta_step: simulation step (joint-space length)
  double epsilon_goal = 0.1;        // epsilon_goal: every particle within this distance of the goal
  // Goal metric. false: joint-space distance to q_goal (2-DOF scenes). true: distance of the
  // tool position to the tool position at q_goal [m] -- for redundant arms contact fixes the
  // tool but not the null space, so a joint-space region would be unreachable by design.
  bool goal_in_tool_space = false;
  double gamma = 0.3;               // gamma: weight of d_Sigma in the NN metric; CERRT/CET: P(contact action)
  double beta_init = 0.1;           // beta_init
  double alpha = 0.1;               // alpha: rate of beta increase
  Eigen::VectorXd sigma_init;       // sigma_init (per joint)
  Eigen::VectorXd sigma_motion;     // sigma_motion (per joint)
  // --- implementation parameters ---
  double contact_tolerance = 0.01;  // distance below which a link / surface pair is in contact [m]
  double goal_bias = 0.1;           // CERRT/CET/RRTConnect: P(sample = q_goal) (thesis: 10 %)
  double range = 1.0;               // max joint-space length of CONNECT / SLIDE extensions
  double epsilon_ec = 0.05;         // wavefront: surfaces within r_s + epsilon_ec of a sphere are its ECs [m]
  double epsilon_position = 0.0;    // STEER stop precision [m]; 0 -> delta_step
  double epsilon_angle = 0.2;       // STEER: |n x potential| below this breaks contact (CONNECT) [-]
  double singularity_threshold = 1e-4;  // STEER: sqrt(det(J J^T)) below this is singular
  double orientation_weight = 0.0;  // STEER: weight of the orientation error (0: position only)
  double min_sphere_radius = 0.05;  // wavefront: smallest free-space sphere [m]
  double robot_radius = 0.0;        // wavefront: clearance for the robot body around the tool point [m]
  int sphere_samples = 24;          // wavefront: candidate children per expanded sphere
  int max_steer_steps = 200;        // STEER iteration cap
  // Acceptance test (extension, off by default): a candidate plan is replayed this many
  // times with fresh noise before it is returned, and rejected (search continues) if fewer
  // than acceptance_threshold of the replays succeed. N = 20 particles under-sample the
  // tails of a belief, so plans that pass their own belief can still fail under noise.
  int acceptance_runs = 0;
  double acceptance_threshold = 0.95;
  double guard_overshoot = 3.0;     // guarded actions travel |dq| + overshoot * sqrt(tr Sigma) + 2 delta_step at most

  // Returns an empty string when valid, otherwise the first problem, naming the field.
  std::string validate(int dof) const;
};

}  // namespace ece::motion_planner
