#include "common/robot/inverse_kinematics.hpp"

#include "common/core/yaml.hpp"

#include <gtest/gtest.h>

#include <random>

namespace ece::robot {
namespace {

const std::string kRobots = std::string(ECE_SHARED_DIR) + "/data/robots";

RobotSetup panda() {
  return loadRobotSetup(yaml::load("robot: {urdf: panda/panda_arm_hand.urdf, tcp_link: panda_hand,\n"
                                   "  tcp_xyz: [0, 0, 0.1034], tcp_rpy: [0, -1.5707963267948966, 0]}",
                                   "test.yaml")["robot"],
                        kRobots)
      .value();
}

// The Panda's "ready" pose (elbow up, hand down), inside every limit.
Eigen::VectorXd ready(const RobotModel& m) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.dof());
  q.head<7>() << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  return q;
}

TEST(InverseKinematics, ConvergesOnThePandaWithinLimits) {
  const RobotSetup s = panda();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-0.6, 0.6);
  int converged = 0;
  const int trials = 40;
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd q_goal = ready(s.model);
    for (int i = 0; i < 7; ++i) q_goal[i] += U(rng);
    q_goal = q_goal.cwiseMax(s.model.lowerLimits()).cwiseMin(s.model.upperLimits());
    const Eigen::Isometry3d goal = s.tcpPose(q_goal);
    const IkResult r = solveIk(s, ready(s.model), goal);
    EXPECT_TRUE(s.model.withinLimits(r.q)) << "trial " << t;
    if (!r.converged) continue;
    ++converged;
    EXPECT_LT((s.tcpPose(r.q).translation() - goal.translation()).norm(), 1.1e-4);
    EXPECT_LT(poseError(s.tcpPose(r.q), goal).tail<3>().norm(), 1.1e-3);
  }
  // Goals within 0.6 rad per joint of the seed: the DLS iteration reaches nearly all.
  EXPECT_GE(converged, trials * 9 / 10);
}

TEST(InverseKinematics, OutOfReachStaysInLimitsAndSaysHowFar) {
  const RobotSetup s = panda();
  Eigen::Isometry3d goal = s.tcpPose(ready(s.model));
  goal.translation() = Eigen::Vector3d(2.0, 0, 0.5);  // the Panda reaches ~0.95 m
  const IkResult r = solveIk(s, ready(s.model), goal);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(s.model.withinLimits(r.q));
  EXPECT_GT(r.position_error_m, 0.9);
  EXPECT_EQ(r.iterations, IkOptions{}.max_iterations);
}

TEST(InverseKinematics, StepRespectsJointStepBoundsLimitsAndLockedJoints) {
  const RobotSetup s = panda();
  const int n = s.model.dof();
  Eigen::VectorXd q = ready(s.model);
  q[3] = s.model.upperLimits()[3];  // joint 4 at its upper limit (-0.0698)
  Eigen::Isometry3d goal = s.tcpPose(q);
  goal.translation() += Eigen::Vector3d(0.3, 0, 0.2);  // needs the elbow to stretch (past the limit)
  IkOptions o;
  o.max_joint_step = Eigen::VectorXd::Constant(n, 0.01);
  o.locked.assign(static_cast<size_t>(n), false);
  o.locked[0] = true;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd dq = ikStep(s, q, goal, o);
    EXPECT_LE(dq.cwiseAbs().maxCoeff(), 0.01 + 1e-12);
    EXPECT_EQ(dq[0], 0.0);
    q += dq;
    ASSERT_TRUE(s.model.withinLimits(q)) << "step " << k;
  }
  // It still moved towards the goal with the other joints.
  EXPECT_LT((s.tcpPose(q).translation() - goal.translation()).norm(), 0.3);
}

TEST(InverseKinematics, PoseErrorIsTheTwistToTheGoal) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  b.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto e = poseError(a, b);
  EXPECT_NEAR((e.head<3>() - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 0, 1e-12);
  EXPECT_NEAR((e.tail<3>() - Eigen::Vector3d(0, 0, 0.5)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace ece::robot
