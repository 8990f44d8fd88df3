#pragma once
// ece_motion_planner: belief-space contact planners on a URDF robot (no DDS).
//
//   PlanRequest req = loadScene("deploy/scenes/grasping-pomdp").request;   // or fill it in
//   req.planner = "ceet_b"; req.time_limit_s = 10; req.seed = 1;
//   PlanResult r = planMotion(req);
//   if (r.status == PlanResult::Status::kBadRequest) report(r.error);   // names the field
//   else if (r.solved()) use(r.policy);                                  // chain of beliefs/actions
//   ValidationResult v = validatePlan(req, r.policy, 100, 7);            // Monte-Carlo replay
//
// planMotion never throws for bad input: unknown planner, a URDF that does not parse, wrong
// vector sizes, NaN, zero particles, start or goal outside the joint limits, unknown tool or
// sensing links and invalid parameters all come back as kBadRequest with a message.
// Planners: rrt_connect, ompl_rrt_connect, cerrt, cet, ceet_b, ceet_e (plannerNames()).
#include "common/policy/policy.hpp"
#include "common/robot/collision.hpp"
#include "services/motion_planner/params.hpp"
#include "services/motion_planner/planner.hpp"

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ece::motion_planner {

struct PlanRequest {
  std::string robot_urdf;       // URDF XML text; when empty, robot_urdf_path is read
  std::string robot_urdf_path;
  std::vector<std::string> sensing_links;
  std::string tool_link;
  robot::Environment environment;
  Eigen::Vector3d workspace_min = Eigen::Vector3d::Constant(-1.0);
  Eigen::Vector3d workspace_max = Eigen::Vector3d::Constant(1.0);
  Eigen::VectorXd q_start;      // start belief N(q_start, sigma_init) (sigma_init in params)
  Eigen::VectorXd q_goal;
  std::string planner = "ceet_b";
  PlannerParams params;
  double time_limit_s = 10.0;
  std::uint64_t seed = 1;
  // Optional: polled while planning; returning true ends the plan as kNotSolved
  // ("cancelled"), so a service can shut down without waiting out the time limit.
  std::function<bool()> cancel;
};

struct PlanResult {
  enum class Status { kSolved, kNotSolved, kBadRequest };
  Status status = Status::kBadRequest;
  std::string error;  // kBadRequest: what is wrong; kNotSolved: why planning stopped
  policy::Policy policy;
  double time_s = 0.0;
  PlannerStats stats;
  bool solved() const { return status == Status::kSolved; }
};

PlanResult planMotion(const PlanRequest& request);

// Replays `policy` `runs` times with fresh start samples and motion noise from the request's
// sigma_init / sigma_motion; success = every action valid with the expected contact state
// and the final configuration within epsilon_goal of q_goal.
policy::ValidationResult validatePlan(const PlanRequest& request, const policy::Policy& policy, int runs, std::uint64_t seed);

// The validated planning problem of a request (what planMotion plans on); throws
// std::invalid_argument with planMotion's kBadRequest message.
PlanningProblem buildPlanningProblem(const PlanRequest& request);

std::vector<std::string> plannerNames();

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Scene {
  std::string name;
  PlanRequest request;  // everything but planner / time limit / seed
};

// Loads <dir>/problem.yaml (which names the URDF and environment files). Throws SceneError
// naming the file and field.
Scene loadScene(const std::string& dir);
// Parses an environment YAML document ("obstacles: [...]"). Throws SceneError.
robot::Environment parseEnvironmentYaml(const std::string& yaml_text);

}  // namespace ece::motion_planner
