#pragma once
// Shared fixtures for the motion planner tests.
#include "common/planning/scene.hpp"
#include "services/motion_planner/motion_planner.hpp"

#include <string>

namespace ece::motion_planner::test {

inline std::string scenesDir() { return std::string(ECE_SOURCE_DIR) + "/deploy/scenes"; }
inline std::string robotsDir() { return std::string(ECE_SHARED_DIR) + "/data/robots"; }

// grasping-pomdp with the start moved closer to the goal corner: small enough for unit tests.
inline PlanRequest smallGripperRequest(const std::string& planner, std::uint64_t seed) {
  PlanRequest r = ece::planning::loadScene(scenesDir() + "/grasping-pomdp").value().request;
  r.q_start = Eigen::Vector2d(4.5, 2.0);
  r.planner = planner;
  r.seed = seed;
  r.time_limit_s = 20.0;
  return r;
}

// A real arm above a table plane; start and goal in free space.
inline PlanRequest realArmRequest(const std::string& urdf, const std::string& tool, const std::string& planner) {
  PlanRequest r;
  r.robot_urdf_path = robotsDir() + "/" + urdf;
  r.tool_link = tool;
  robot::Obstacle table;
  table.name = "table";
  table.kind = robot::Obstacle::Kind::kPlane;
  table.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, -0.05);
  table.size = Eigen::Vector3d(4.0, 4.0, 0.0);
  r.environment.obstacles.push_back(table);
  r.workspace_min = Eigen::Vector3d(-1.2, -1.2, 0.0);
  r.workspace_max = Eigen::Vector3d(1.2, 1.2, 1.5);
  r.planner = planner;
  r.seed = 3;
  r.time_limit_s = 20.0;
  return r;
}

// A chain of `joints` revolute joints (links l0 .. l<joints>, a box each), as a hostile
// client generates one: 3000 joints are ~0.7 MB of URDF, and a policy node of such a robot
// would carry a 3000 x 3000 covariance (72 MB).
inline std::string chainUrdf(int joints) {
  std::string urdf = "<robot name='chain'><link name='l0'/>";
  for (int i = 1; i <= joints; ++i) {
    const std::string n = std::to_string(i), parent = std::to_string(i - 1);
    urdf += "<link name='l" + n + "'><collision><geometry><sphere radius='0.01'/></geometry></collision></link>" +
            "<joint name='j" + n + "' type='revolute'><parent link='l" + parent + "'/><child link='l" + n +
            "'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>";
  }
  return urdf + "</robot>";
}

}  // namespace ece::motion_planner::test
