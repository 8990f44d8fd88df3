#include "common/robot/robot_setup.hpp"

#include "common/core/yaml.hpp"

#include <gtest/gtest.h>

namespace ece::robot {
namespace {

const std::string kRobots = std::string(ECE_SHARED_DIR) + "/data/robots";

Result<RobotSetup> load(const std::string& yaml_text) {
  return loadRobotSetup(yaml::load(yaml_text, "test.yaml")["robot"], kRobots);
}

TEST(RobotSetup, PandaTcpIsTheHandFrame) {
  auto s = load(
      "robot: {urdf: panda/panda_arm_hand.urdf, base_xyz: [0.1, 0, 0.5], tcp_link: panda_hand,\n"
      "        tcp_xyz: [0, 0, 0.1034], tcp_rpy: [0, -1.5707963267948966, 0]}");
  ASSERT_TRUE(s) << s.error();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(s->model.dof());
  const Eigen::Isometry3d X_WH = Eigen::Translation3d(0.1, 0, 0.5) * s->model.linkPose(q, s->tcp_link);
  const Eigen::Isometry3d X_WT = s->tcpPose(q);
  // The TCP is 10.34 cm along the hand's z, and its x (the fingers) is the hand's z.
  EXPECT_NEAR((X_WT.translation() - (X_WH * Eigen::Vector3d(0, 0, 0.1034))).norm(), 0.0, 1e-12);
  EXPECT_NEAR(X_WT.linear().col(0).dot(X_WH.linear().col(2)), 1.0, 1e-12);
  // The Jacobian predicts the TCP motion of a small joint step.
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(s->model.dof());
  dq(1) = 1e-6;
  dq(3) = -1e-6;
  const Eigen::Vector3d v = s->tcpJacobian(q).topRows(3) * dq;
  EXPECT_NEAR((s->tcpPose(q + dq).translation() - X_WT.translation() - v).norm(), 0.0, 1e-9);
}

TEST(RobotSetup, ErrorsNameTheKey) {
  EXPECT_EQ(load("robot: {urdf: panda/panda_arm_hand.urdf, tcp_link: hand}").error().rfind(
                "robot.tcp_link: \"hand\" is not a link of panda (links: ", 0),
            0u);
  EXPECT_EQ(load("robot: {tcp_link: panda_hand}").error(), "robot.urdf: missing");
  EXPECT_NE(load("robot: {urdf: nope.urdf, tcp_link: a}").error().find("robot.urdf: cannot read URDF file"),
            std::string::npos);
  EXPECT_EQ(load("robot: {urdf: panda/panda_arm_hand.urdf, tcp_link: panda_hand, tcp_xyz: [1, 2]}").error(),
            "robot.tcp_xyz: expected 3 numbers, got 2");
  EXPECT_EQ(load("other: 1").error(), "robot: expected a map with urdf, tcp_link, ...");
}

}  // namespace
}  // namespace ece::robot
