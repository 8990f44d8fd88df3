#pragma once
// Motion feasibility of a grasp strategy (requests with check_motion): the approach and
// slide phases as motion-planning problems for a translating hand whose orientation the
// strategy fixes (Sec. 7.2.3: the Soma GUI checked strategies "for motion feasibility").
// Domain code: builds planning::PlanRequest values; the grasp_planner process sends
// them to the motion_planner process (tests/integration plans them in-process).
//
//   MotionQueries q = motionQueries(graph, strategy, request, config.hardware);
//   if (!q.infeasible.empty()) drop(strategy, q.infeasible);       // decided geometrically
//   for (const MotionPhase& p : q.phases) ask_motion_planner(p.request);
//
// Model (our decision; HardwareConfig::motion_check holds the numbers):
// - robot: `floatingHandUrdf`, three prismatic joints x, y, z (world frame) carrying one
//   box link "hand" rotated by the strategy's hand orientation R_WH; q is the box centre.
//   The hand is the sensing link: touching the support surface or the EC's wall is allowed.
// - environment: motionEnvironment() (graph_environment.hpp).
// - approach: from the pre-approach point to approach_clearance_m above touch-down (the
//   guarded descent covers the rest).
// - slide (strategies that slide): a straight sweep from touch-down along the slide
//   direction decides where the slide ends: at the first wall for wall and corner grasps,
//   after the strategy's slide distance otherwise; a wall met earlier by a strategy that
//   does not use one makes it infeasible. The planner is then asked for that segment.
#include "common/planning/request.hpp"
#include "services/grasp_planner/graph_environment.hpp"
#include "services/grasp_planner/grasp_planner.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace ece::grasp {

struct MotionPhase {
  std::string name;  // "approach" or "slide", with an arm kArmApproachPhase
  planning::PlanRequest request;
};

struct MotionQueries {
  std::vector<MotionPhase> phases;
  std::string infeasible;  // non-empty: the strategy fails before any planning, and why
};

// With an arm (hw.arm.robot) and a strategy the arm check kept (arm_q): the one phase,
// "arm approach", the arm in joint space from its home (arm.seed_rad) to arm_q among the
// graph's slabs and goods (armEnvironment), no link within arm.clearance_m of them; planner
// motion_check.arm_planner. motionQueries() returns it in place of the hand's phases: the
// arm check has followed the hand's path from the first pose on.
inline constexpr const char* kArmApproachPhase = "arm approach";
MotionPhase armApproach(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request,
                        const HardwareConfig& hw);

// URDF text of the translating hand; joint limits [lower, upper] per axis.
std::string floatingHandUrdf(const Eigen::Matrix3d& R_WH, const MotionCheckParams& params, const Eigen::Vector3d& lower,
                             const Eigen::Vector3d& upper);

MotionQueries motionQueries(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request,
                            const HardwareConfig& hw);

}  // namespace ece::grasp
