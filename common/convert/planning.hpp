#pragma once
// Wire <-> domain for motion planning: idl/Planning.idl <-> common/planning (PlanRequest,
// PlanResult), common/policy (Policy), common/belief (Belief) and common/robot
// (ContactState, Environment). Library ece_convert_planning: clients of the motion planner
// (grasp planner, executor) and the motion planner itself link it; no planner code.
//
//   auto req = ece::convert::fromMsg(wire, scenes_dir);   // decodes; parses the URDF once
//   if (!req) return ece::convert::failedPlanResultMsg("invalid request: " + req.error());
//   ece::planning::PlanResult r = planMotion(*req);        // validates (makePlanningProblem)
//   return ece::convert::toMsg(r, *req, *req->robot);
//
// Contacts travel by name (robot link, environment surface) while the domain uses link and
// surface indices, so every conversion that touches a ContactState takes the robot model
// and the environment the indices refer to.

#include "common/convert/convert.hpp"
#include "common/planning/request.hpp"
#include "common/robot/named_contact.hpp"

#include <ece/msg/Planning.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace ece::convert {

// ---- configurations -------------------------------------------------------------------
ece::msg::Configuration toConfigurationMsg(const Eigen::VectorXd& q);
// Every entry finite; with dof >= 0 exactly dof entries.
Result<Eigen::VectorXd> fromMsg(const ece::msg::Configuration& msg, int dof,
                                const std::string& field = "configuration");

// ---- contact states -------------------------------------------------------------------
// Surface names as robot::Environment::surfaceName() spells them ("floor/+z", "table").
ece::msg::ContactState toMsg(const robot::ContactState& contact, const robot::RobotModel& model,
                             const robot::Environment& env);
// Link and surface must exist, each (link, surface) pair at most once, and the normal must
// be the surface's outward unit normal (within 1e-3; the environment's exact normal is
// kept). Closest points and distances are not on the wire and stay zero.
Result<robot::ContactState> fromMsg(const ece::msg::ContactState& msg, const robot::RobotModel& model,
                                    const robot::Environment& env, const std::string& field = "contact_state");

// Contacts by name (robot::NamedContact), as robots and executors report them: no model to
// check against, so only names non-empty and normals finite.
ece::msg::ContactState toMsg(const robot::NamedContacts& contacts);
Result<robot::NamedContacts> fromMsg(const ece::msg::ContactState& msg, const std::string& field = "contact_state");

// ---- beliefs --------------------------------------------------------------------------
// Covariance row-major (DOF x DOF).
ece::msg::Belief toMsg(const belief::Belief& belief, const robot::RobotModel& model, const robot::Environment& env);
ece::msg::Belief toBeliefMsg(const policy::PolicyNode& node, const robot::RobotModel& model,
                             const robot::Environment& env);
// At least one particle, each with the robot's DOF entries, all finite; mean and covariance
// must have the right size and be finite (the domain belief recomputes them from the
// particles); sqrt_trace finite and >= 0.
Result<belief::Belief> fromMsg(const ece::msg::Belief& msg, const robot::RobotModel& model,
                               const robot::Environment& env, const std::string& field = "belief");

// ---- contact sensing ------------------------------------------------------------------
ece::msg::ContactSensing toMsg(const policy::SensorModel& sensing);
// model "" is contact_state, normal_tolerance 0 the default 15 deg; names non-empty, a link at
// most once (SensorModel::check). Whether the links are sensing links is the request's check.
Result<policy::SensorModel> fromMsg(const ece::msg::ContactSensing& msg, const std::string& field = "sensing");

// ---- policies -------------------------------------------------------------------------
ece::msg::ActionType toMsg(policy::ActionType type);
Result<policy::ActionType> fromMsg(ece::msg::ActionType type, const std::string& field = "action");
// header.frame_id = the URDF root link (frame W of the model); the stamp is left to the
// caller. Edges carry the action's q_target; dq is not on the wire.
ece::msg::Policy toMsg(const policy::Policy& policy, const robot::RobotModel& model, const robot::Environment& env,
                       const std::string& planner);
// joint_names must equal the model's; node ids must equal their index with root 0 (the
// domain policy is rooted at node 0); the structure must pass policy::checkPolicyGraph (the
// executor's rules: existing distinct nodes, one action per node, probabilities per action
// summing to 1, distinct sibling observations, an action at every node that is neither a
// goal nor unsolved, no cycle). Each action's dq is rebuilt as target - mean of the source
// node, which is how the planners define it; `contingent` goes to every action.
// success_probability is not trusted: policy::successProbability recomputes it.
Result<policy::Policy> fromMsg(const ece::msg::Policy& msg, const robot::RobotModel& model,
                               const robot::Environment& env);

// ---- environment ----------------------------------------------------------------------
// A box obstacle becomes a Surface with its pose and half extents; a plane one with
// half_extents.z = 0 (normal = +z of the pose).
std::vector<ece::msg::Surface> toSurfaceMsgs(const robot::Environment& env);
// Names non-empty, unique and without '/' (box faces are named "<box>/+x", ...); pose
// checked as by fromMsg(Pose); half extents x, y > 0 and z > 0 (box) or z = 0 (plane).
Result<robot::Environment> environmentFromMsg(const std::vector<ece::msg::Surface>& surfaces,
                                              const std::string& field = "surfaces");

// ---- plan request ---------------------------------------------------------------------
// Names accepted in PlanRequest.parameters: every planning::paramFields() entry without a
// dedicated wire field (sigma_init and sigma_motion also as sigma_init[i] for joint i;
// goal_space as the index of its choice, 0 joint, 1 tool), and workspace_{min,max}_{x,y,z}.
std::vector<std::string> planParameterNames();

// Client side: robot as URDF text (robot_urdf_path is read when robot_urdf is empty; an
// unreadable file leaves robot_urdf empty, which the motion planner rejects), environment as
// surfaces, every parameter explicit, so fromMsg(toMsg(r), "") reproduces r. request and
// header are left to the bus Client.
ece::msg::PlanRequest toMsg(const planning::PlanRequest& request);

// Service side: decodes what only the wire can get wrong (non-finite or negative wire
// numbers, unknown, duplicate or out-of-bounds parameters, a scene that is not a folder name
// or not known, surfaces next to a scene, a URDF that does not parse); the content is
// checked once, by planning::makePlanningProblem. `scene` names a folder of scenes_dir with
// a problem.yaml; it supplies the robot (unless robot_urdf is set), the environment (then
// surfaces must be empty), the workspace and every field left at its zero value (empty
// start/goal/tool_frame/sensing_links, sigma_init = 0, goal_tolerance = 0). Without a scene
// the robot comes from robot_urdf, the environment from surfaces, the workspace from the
// surfaces' bounding box, and sigma_motion must be given as a parameter. parameters
// override last. The parsed robot is in the result's `robot`. `limits` are checked before
// the work they bound: the URDF's bytes before it is parsed, its joints and links before the
// model is built (also for a scene's robot), particles x dof once both are known; each
// error names the limit ("robot has 3000 joints, more than max_joints = 64").
Result<planning::PlanRequest> fromMsg(const ece::msg::PlanRequest& msg, const std::string& scenes_dir,
                                      const planning::RequestLimits& limits = {});

// ---- plan result ----------------------------------------------------------------------
// kSolved: success with the policy (planner = request.planner). kBadRequest: "invalid
// request: <error>". kNotSolved: "no solution: <why> (<planner>, <time> s)". Statistics
// are filled in every case. request and header are set by the bus Server.
ece::msg::PlanResult toMsg(const planning::PlanResult& result, const planning::PlanRequest& request,
                           const robot::RobotModel& model);
ece::msg::PlanResult failedPlanResultMsg(const std::string& error);

// The CDR size of toMsg(result, request, model) in bytes, from the policy's sizes without
// building the message (which for a large robot is the memory to avoid): every field at its
// worst-case alignment, so never below the encoded size; 512 bytes are reserved for the
// request id and header the bus Server fills in.
std::size_t estimatePlanResultBytes(const planning::PlanResult& result, const planning::PlanRequest& request,
                                    const robot::RobotModel& model);

}  // namespace ece::convert
