#pragma once
// Damped-least-squares inverse kinematics of a RobotSetup's TCP, inside the joint limits.
//
//   IkResult r = solveIk(setup, q_seed, X_WT_goal);          // iterate to the pose
//   if (r.converged) use(r.q);                               // else r.position_error_m ...
//   Eigen::VectorXd dq = ikStep(setup, q, X_WT_goal, opts);  // one step (a control cycle)
//
// One step solves  dq = W J^T (J W J^T + lambda^2 I)^-1 e  for the TCP Jacobian J (world
// frame, robot_setup.hpp) and the pose error twist e = [p_goal - p; theta_goal-from-current],
// where W masks the joints allowed to move. A joint that the step would push across a limit
// is locked and the step solved again (an active set), so q + dq is always within limits
// without bending the motion the way clamping afterwards would. Continuous joints have no
// limits. The damping keeps the step bounded near singularities and out of reach, where the
// solution is the closest pose in the least-squares sense.
#include "common/robot/robot_setup.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace ece::robot {

struct IkOptions {
  double damping = 0.05;               // lambda (units of the error: m, rad)
  double position_tolerance_m = 1e-4;  // solveIk: converged below both tolerances
  double orientation_tolerance_rad = 1e-3;
  int max_iterations = 300;  // solveIk
  // Per step: the error is clamped to these before solving (keeps the linearisation valid
  // and bounds the TCP speed when a step is one control cycle) ...
  double max_linear_step_m = 0.05;
  double max_angular_step_rad = 0.25;
  // ... and dq is scaled uniformly so that |dq_i| <= max_joint_step[i] (empty: no bound).
  Eigen::VectorXd max_joint_step;
  // Joints that must not move (e.g. a hand's fingers); empty = every joint may move.
  std::vector<bool> locked;
};

// [p_goal - p; axis*angle of R_goal R^T], both in the world frame.
Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_WT_goal);

// One DLS step from q towards the goal: q + dq is within the joint limits (q itself is
// clamped first when it is not). q.size() must be setup.model.dof().
Eigen::VectorXd ikStep(const RobotSetup& setup, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WT_goal,
                       const IkOptions& options = {});

struct IkResult {
  Eigen::VectorXd q;  // the last iterate (within limits), converged or not
  bool converged = false;
  int iterations = 0;
  double position_error_m = 0;
  double orientation_error_rad = 0;
};

// Iterates ikStep from q_seed until the pose is within the tolerances or max_iterations.
IkResult solveIk(const RobotSetup& setup, const Eigen::VectorXd& q_seed, const Eigen::Isometry3d& X_WT_goal,
                 const IkOptions& options = {});

}  // namespace ece::robot
