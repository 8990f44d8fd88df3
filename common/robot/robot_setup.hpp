#pragma once
// A robot as the processes that drive it meet it: the URDF model, where its base stands in
// the world, and the tool frame (TCP) that hybrid automata call "EE" (the grasp planner's
// hand frame: x along the fingers, z the palm normal). The simulator and the contingency
// executor read the same `robot:` section, so both mean the same pose by "the hand":
//
//   robot:
//     urdf: ../../../../shared/data/robots/panda/panda_arm_hand.urdf  # relative to the YAML file
//     base_xyz: [0, 0, 0]          # X_W_base, URDF root in the world [m]
//     base_rpy: [0, 0, 0]          # [rad]
//     tcp_link: panda_hand
//     tcp_xyz: [0, 0, 0.1034]      # TCP in tcp_link [m]
//     tcp_rpy: [0, -1.5707963, 0]  # [rad]
//
//   auto setup = ece::robot::loadRobotSetup(yaml["robot"], dir_of_yaml);  // Result
//   Eigen::Isometry3d X_WT = setup->tcpPose(q);

#include "common/core/result.hpp"
#include "common/robot/robot_model.hpp"

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace ece::robot {

struct RobotSetup {
  RobotModel model;
  std::string urdf_path;  // as resolved
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // URDF root in the world
  int tcp_link = -1;                                        // index in model.links()
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();  // TCP in the tcp_link frame

  // X_W_T for configuration q (q.size() == model.dof()).
  Eigen::Isometry3d tcpPose(const Eigen::VectorXd& q) const;
  // 6 x dof geometric Jacobian of the TCP, [v_W; w_W].
  Eigen::MatrixXd tcpJacobian(const Eigen::VectorXd& q) const;
  // The links the TCP link carries (the hand): the TCP link and its descendants, ascending.
  std::vector<int> handLinks() const;
  // The dofs on the chain from the root to the TCP link (the arm; the hand's are not), ascending.
  std::vector<int> armDofs() const;
};

// The `robot:` section; relative URDF paths are resolved against `base_dir`. Errors name the
// key ("robot.tcp_link: \"hand\" is not a link of panda (links: ...)").
Result<RobotSetup> loadRobotSetup(const YAML::Node& robot, const std::string& base_dir,
                                  const std::string& where = "robot", const UrdfOptions& limits = {});

}  // namespace ece::robot
