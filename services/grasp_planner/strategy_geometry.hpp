#pragma once
// Internal: where and how the hand moves for a symbolic strategy (shared by the hybrid
// automaton conversion and the search, which records the chosen hand yaw).

#include "common/ece_graph/ece_graph.hpp"
#include "services/grasp_planner/config.hpp"
#include "services/grasp_planner/strategy.hpp"

#include <Eigen/Geometry>

#include <string>
#include <unordered_map>
#include <vector>

namespace ece::grasp {

struct StrategyGeometry {
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();         // support surface normal
  Eigen::Vector3d slide_dir_W = Eigen::Vector3d::UnitX();  // horizontal direction of motion
  Eigen::Matrix3d R_WH = Eigen::Matrix3d::Identity();      // hand orientation during the strategy
  Eigen::Vector3d p_touch_W = Eigen::Vector3d::Zero();     // where the hand touches the surface
  Eigen::Vector3d p_pre_W = Eigen::Vector3d::Zero();       // pre-approach point above it
  double descent_m = 0.0;                                  // guarded move length (to below the surface)
  double slide_m = 0.0;                                    // slide length (pile strategies, edge push)
  double push_m = 0.0;                                     // ConnectPile push length (0 when no ConnectPile)
  double support_m = 0.0;                                  // along slide_dir_W to the wall / corner (0: none)
  Eigen::Vector3d lift_W = Eigen::Vector3d::Zero();        // the lift after the grasp, relative
  double finger_slope_deg = 0.0;                           // theta
  int hand_yaw_deg = 0;                                    // yaw of the fingers about world z, snapped to R
  bool in_bin = false;                                     // theta of Sec. 6.2.3 applies
};

// The lookups computeGeometry() needs, built once when it runs for many strategies of one
// graph (each would otherwise search the nodes by id and scan every edge).
struct GeometryIndex {
  explicit GeometryIndex(const EceGraph& graph);
  std::unordered_map<std::string, std::size_t> by_id;
  std::vector<int> walls_of;  // per node: how many of its edges go to a wall
};

StrategyGeometry computeGeometry(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request,
                                 const HardwareConfig& hw, const GeometryIndex* index = nullptr);

}  // namespace ece::grasp
