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

}  // namespace ece::motion_planner::test
