#include "common/robot/inverse_kinematics.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ece::robot {

Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_WT_goal) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = X_WT_goal.translation() - X_WT.translation();
  const Eigen::AngleAxisd aa(X_WT_goal.linear() * X_WT.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

namespace {

Eigen::VectorXd clampToLimits(const RobotModel& model, Eigen::VectorXd q) {
  for (int i = 0; i < model.dof(); ++i)
    if (!model.isContinuous(i)) q[i] = std::clamp(q[i], model.lowerLimits()[i], model.upperLimits()[i]);
  return q;
}

}  // namespace

Eigen::VectorXd ikStep(const RobotSetup& setup, const Eigen::VectorXd& q_in, const Eigen::Isometry3d& X_WT_goal,
                       const IkOptions& o) {
  const RobotModel& model = setup.model;
  const int n = model.dof();
  if (q_in.size() != n) throw std::invalid_argument("ikStep: q has the wrong size");
  const Eigen::VectorXd q = clampToLimits(model, q_in);
  Eigen::Matrix<double, 6, 1> e = poseError(setup.tcpPose(q), X_WT_goal);
  const double lin = e.head<3>().norm(), ang = e.tail<3>().norm();
  if (lin > o.max_linear_step_m) e.head<3>() *= o.max_linear_step_m / lin;
  if (ang > o.max_angular_step_rad) e.tail<3>() *= o.max_angular_step_rad / ang;
  const Eigen::MatrixXd J = setup.tcpJacobian(q);

  std::vector<bool> active(static_cast<size_t>(n), true);
  for (int i = 0; i < n && i < static_cast<int>(o.locked.size()); ++i) active[static_cast<size_t>(i)] = !o.locked[i];
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
  // At most n passes: each one locks at least one more joint or ends.
  for (int pass = 0; pass <= n; ++pass) {
    Eigen::MatrixXd Jw = J;
    for (int i = 0; i < n; ++i)
      if (!active[static_cast<size_t>(i)]) Jw.col(i).setZero();
    const Eigen::Matrix<double, 6, 6> A =
        Jw * Jw.transpose() + o.damping * o.damping * Eigen::Matrix<double, 6, 6>::Identity();
    dq = Jw.transpose() * A.ldlt().solve(e);
    bool locked_more = false;
    for (int i = 0; i < n; ++i) {
      if (!active[static_cast<size_t>(i)] || model.isContinuous(i)) continue;
      const double next = q[i] + dq[i];
      if (next > model.upperLimits()[i] + 1e-12 || next < model.lowerLimits()[i] - 1e-12) {
        active[static_cast<size_t>(i)] = false;
        locked_more = true;
      }
    }
    if (!locked_more) break;
  }
  if (o.max_joint_step.size() == n) {
    double scale = 1.0;
    for (int i = 0; i < n; ++i)
      if (std::abs(dq[i]) > o.max_joint_step[i]) scale = std::min(scale, o.max_joint_step[i] / std::abs(dq[i]));
    dq *= scale;
  }
  // The active set keeps q + dq inside; clamping only removes rounding.
  return clampToLimits(model, q + dq) - q_in;
}

IkResult solveIk(const RobotSetup& setup, const Eigen::VectorXd& q_seed, const Eigen::Isometry3d& X_WT_goal,
                 const IkOptions& options) {
  IkResult r;
  r.q = clampToLimits(setup.model, q_seed);
  for (;; ++r.iterations) {
    const Eigen::Matrix<double, 6, 1> e = poseError(setup.tcpPose(r.q), X_WT_goal);
    r.position_error_m = e.head<3>().norm();
    r.orientation_error_rad = e.tail<3>().norm();
    r.converged = r.position_error_m <= options.position_tolerance_m &&
                  r.orientation_error_rad <= options.orientation_tolerance_rad;
    if (r.converged || r.iterations >= options.max_iterations) break;
    r.q += ikStep(setup, r.q, X_WT_goal, options);
  }
  return r;
}

}  // namespace ece::robot
