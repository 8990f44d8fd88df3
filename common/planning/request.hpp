#pragma once
// The motion-planning API that is not the planners: what a client asks (PlanRequest), what
// the motion planner answers (PlanResult), and the validated problem the planners work on.
// The grasp planner, the executor and the simulator build requests with it without linking
// any planner; services/motion_planner implements planMotion() on top of it.
//
//   PlanRequest req = loadScene("deploy/scenes/grasping-pomdp").value().request;
//   req.planner = "ceet_b"; req.time_limit_s = 10; req.seed = 1;
//   Result<PlanningProblem> problem = makePlanningProblem(req);   // the one validation
//   if (!problem) report(problem.error());                        // names the field
#include "common/core/result.hpp"
#include "common/planning/params.hpp"
#include "common/policy/policy.hpp"
#include "common/robot/collision.hpp"
#include "common/robot/robot_model.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ece::planning {

// What a planner reports while it plans (PlanRequest::progress).
struct PlanProgress {
  double elapsed_s = 0.0;
  long iterations = 0;
  double success_probability = 0.0;        // P(pi) of the best policy so far (conformant: 0 or 1)
  int open_contingencies = 0;              // unsolved branches of that policy
  const policy::Policy* policy = nullptr;  // the new best policy; nullptr when it did not change
};

// CEET's search state after one iteration (PlanRequest::trace): what thesis Fig. 3.11 plots.
struct SearchTrace {
  // kPlanRejected: the iteration's candidate failed the acceptance test; s may have dropped
  // (CeetPlanner::resyncSphere).
  enum class Event { kIteration, kSphereReached, kBacktrack, kRandomPhase, kNewSequence, kPlanRejected };
  Event event = Event::kIteration;
  long iteration = 0;
  double elapsed_s = 0.0;
  int sphere = 0;       // s, the current sphere
  int next_sphere = 0;  // s_next
  double beta = 0.0;
  int stuck_count = 0;  // k_s
  double gamma = 0.0;   // the NN weight in use (PlannerParams::gamma_schedule)
  // kNewSequence (an attempt's start): the sphere sequence, centre x, y, z and radius [m].
  std::vector<Eigen::Vector4d> spheres;
};

struct PlanRequest {
  std::string robot_urdf;  // URDF XML text; when empty, robot_urdf_path is read
  std::string robot_urdf_path;
  // The parsed robot, when the caller has parsed robot_urdf already (the motion planner's
  // wire decoding does, to check joint names): makePlanningProblem then uses it instead of
  // parsing the URDF a second time.
  std::shared_ptr<const robot::RobotModel> robot;
  std::vector<std::string> sensing_links;
  // How contact is observed (tactile patches, force normals): what contingent planners
  // branch on and what the returned policy's observations mean.
  policy::SensorModel sensing;
  std::string tool_link;
  robot::Environment environment;
  Eigen::Vector3d workspace_min = Eigen::Vector3d::Constant(-1.0);
  Eigen::Vector3d workspace_max = Eigen::Vector3d::Constant(1.0);
  Eigen::VectorXd q_start;  // start belief N(q_start, sigma_init) (sigma_init in params)
  Eigen::VectorXd q_goal;
  std::string planner = "ceet_b";
  PlannerParams params;
  double time_limit_s = 10.0;
  std::uint64_t seed = 1;
  // Optional: polled while planning; returning true ends the plan as kNotSolved
  // ("cancelled"), so a service can shut down without waiting out the time limit.
  std::function<bool()> cancel;
  // Optional: called by the contingent planners (concerrt, concet) with every better policy
  // (anytime planning) and otherwise at most once per second.
  std::function<void(const PlanProgress&)> progress;
  // Optional: called by CEET after every iteration (benchmarks; thesis Fig. 3.11).
  std::function<void(const SearchTrace&)> trace;
  // Memory cap of the search: tree nodes x particles x dof (a belief tree node holds a
  // belief of particles x dof numbers; an RRT node one configuration). A plan whose tree
  // reaches it stops as kNotSolved naming the limit. 0: no cap.
  long max_tree_values = 0;
};

struct PlannerStats {
  long iterations = 0;
  long nodes = 0;
  std::uint64_t collision_checks = 0;
  int rejected_plans = 0;       // candidates the acceptance test turned down
  int restarts = 0;             // CEET attempts started over (PlannerParams::restart_iterations)
  long acceptance_replays = 0;  // replays run by the acceptance test, all candidates together
};

struct PlanResult {
  enum class Status { kSolved, kNotSolved, kBadRequest };
  Status status = Status::kBadRequest;
  std::string error;  // kBadRequest: what is wrong; kNotSolved: why planning stopped
  policy::Policy policy;
  // P(pi) of the returned policy (policy::successProbability): 1 for a conformant plan, the
  // probability mass that reaches the goal for a contingent one; 0 when not solved.
  double success_probability = 0.0;
  double time_s = 0.0;
  PlannerStats stats;
  bool solved() const { return status == Status::kSolved; }
};

// What one request may cost the motion planner, each limit checked before the work it
// bounds starts; the names are the service's config keys (services/motion_planner/README.md).
// The defaults admit every shipped scene and robot with margin (at most 22 links, 21
// joints, 23 KB of URDF, 20 particles x 10 joints) and keep a reply under 4 MiB.
struct RequestLimits {
  std::size_t max_urdf_bytes = 256 * 1024;        // URDF text, before it is parsed
  int max_joints = 64;                            // <joint> elements (fixed included), before the model is built
  int max_links = 64;                             // <link> elements
  long max_belief_values = 20000;                 // particles x dof of a belief, before planning
  int max_policy_nodes = 1000;                    // nodes of a returned policy, before serializing
  std::size_t max_reply_bytes = 4 * 1024 * 1024;  // estimated reply size, before serializing
  long max_tree_values = 10'000'000;              // tree nodes x particles x dof, while planning (80 MB)

  robot::UrdfOptions urdf() const { return {max_urdf_bytes, max_joints, max_links}; }
};

// What the planners plan on: a request that passed makePlanningProblem.
struct PlanningProblem {
  std::shared_ptr<const robot::RobotModel> model;
  robot::Environment environment;
  std::vector<std::string> sensing_links;
  policy::SensorModel sensing;
  std::string tool_link;
  Eigen::VectorXd q_start;  // mean of the start belief N(q_start, sigma_init)
  Eigen::VectorXd q_goal;   // goal: every particle within epsilon_goal
  // Workspace box for the tool point (wavefront bounds, CET sampling). An axis with
  // min == max is not explored (planar robots).
  Eigen::Vector3d workspace_min = Eigen::Vector3d::Constant(-1.0);
  Eigen::Vector3d workspace_max = Eigen::Vector3d::Constant(1.0);
  PlannerParams params;
  std::function<void(const PlanProgress&)> progress;  // PlanRequest::progress
  std::function<void(const SearchTrace&)> trace;      // PlanRequest::trace
};

// The one validation of a request: the robot (request.robot, else the URDF parsed once),
// start and goal sizes, finiteness and joint limits, tool and sensing links, every parameter
// within its bounds (validate(params)), the obstacles and the workspace box, and the time
// limit. The planner name is the motion planner's to check (its registry). Errors name the
// request field: "q_goal[1] = 99 is outside the joint limits [0.4, 5] of joint 'z'".
Result<PlanningProblem> makePlanningProblem(const PlanRequest& request);

}  // namespace ece::planning
