#pragma once
// The ECE graph as collision geometry, for the motion check (motion_feasibility.hpp) and the
// arm check (GraspPlanner::armCheck): support surfaces become slabs below their plane over
// the surface's hand-region footprint; walls slabs behind their plane, from the support up
// to the node's height_m (motion_check.wall_height_m where perception gave none), as long
// as the wall and at least as long as the support's side beside it. Piles and objects are not
// obstacles of the hand's motion check: the hand pushes into piles on purpose.
#include "common/ece_graph/ece_graph.hpp"
#include "common/robot/collision.hpp"
#include "services/grasp_planner/config.hpp"

namespace ece::grasp {

// Box obstacles in the graph's frame, named by node id.
robot::Environment motionEnvironment(const EceGraph& graph, const MotionCheckParams& params);
// The same in the base frame of the hardware's arm (hw.arm.robot, which must be set), plus
// the piles and objects as their hand-region boxes (after the supports and walls): what the
// arm check and the arm's approach plan collide with.
robot::Environment armEnvironment(const EceGraph& graph, const HardwareConfig& hw);

}  // namespace ece::grasp
