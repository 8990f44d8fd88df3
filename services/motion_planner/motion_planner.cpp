#include "services/motion_planner/motion_planner.hpp"

#include "services/motion_planner/planners.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace ece::motion_planner {
namespace {

std::string vectorProblem(const std::string& field, const Eigen::VectorXd& v, int dof) {
  if (v.size() != dof) return field + " has " + std::to_string(v.size()) + " values, the robot has " + std::to_string(dof) + " joints";
  if (!v.allFinite()) return field + " contains NaN or infinity";
  return "";
}

// Validates the request and builds the planning problem; returns the error or "".
std::string buildProblem(const PlanRequest& req, PlanningProblem* out) {
  if (plannerRegistry().count(req.planner) == 0) {
    std::string names;
    for (const auto& n : plannerNames()) names += (names.empty() ? "" : ", ") + n;
    return "unknown planner '" + req.planner + "' (known: " + names + ")";
  }
  if (!(req.time_limit_s > 0) || !std::isfinite(req.time_limit_s)) return "time_limit_s must be positive and finite";
  std::shared_ptr<const robot::RobotModel> model;
  try {
    model = std::make_shared<const robot::RobotModel>(req.robot_urdf.empty() ? robot::RobotModel::fromUrdfFile(req.robot_urdf_path)
                                                                             : robot::RobotModel::fromUrdfString(req.robot_urdf));
  } catch (const std::exception& e) {
    return std::string("robot: ") + e.what();
  }
  const int dof = model->dof();
  if (dof == 0) return "robot: URDF has no movable joints";
  if (auto e = vectorProblem("q_start", req.q_start, dof); !e.empty()) return e;
  if (auto e = vectorProblem("q_goal", req.q_goal, dof); !e.empty()) return e;
  if (!model->withinLimits(req.q_start)) return "q_start is outside the joint limits";
  if (!model->withinLimits(req.q_goal)) return "q_goal is outside the joint limits";
  if (auto e = req.params.validate(dof); !e.empty()) return "parameters: " + e;
  if (model->linkIndex(req.tool_link) < 0) return "tool_link '" + req.tool_link + "' is not a link of the robot";
  for (const auto& l : req.sensing_links)
    if (model->linkIndex(l) < 0) return "sensing link '" + l + "' is not a link of the robot";
  for (const auto& o : req.environment.obstacles) {
    if (!o.X_WO.matrix().allFinite() || !o.size.allFinite()) return "obstacle '" + o.name + "': pose or size not finite";
    if (o.size.head<2>().minCoeff() <= 0 || (o.kind == robot::Obstacle::Kind::kBox && o.size[2] <= 0))
      return "obstacle '" + o.name + "': size must be positive";
  }
  if (!req.workspace_min.allFinite() || !req.workspace_max.allFinite() || (req.workspace_max - req.workspace_min).minCoeff() < 0)
    return "workspace: min must be <= max and finite";
  out->model = model;
  out->environment = req.environment;
  out->sensing_links = req.sensing_links;
  out->tool_link = req.tool_link;
  out->q_start = req.q_start;
  out->q_goal = req.q_goal;
  out->workspace_min = req.workspace_min;
  out->workspace_max = req.workspace_max;
  out->params = req.params;
  return "";
}

}  // namespace

std::vector<std::string> plannerNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : plannerRegistry()) names.push_back(name);
  return names;
}

PlanResult planMotion(const PlanRequest& request) {
  PlanResult result;
  PlanningProblem problem;
  if (auto e = buildProblem(request, &problem); !e.empty()) {
    result.error = e;
    return result;
  }
  try {
    auto planner = makePlanner(request.planner, problem, request.seed);
    const Termination termination(request.time_limit_s, -1, request.cancel);
    planner->setup();
    const bool ok = planner->solve(termination);
    result.time_s = termination.elapsed();
    result.stats = planner->stats();
    if (ok) {
      result.status = PlanResult::Status::kSolved;
      result.policy = planner->policy();
    } else {
      result.status = PlanResult::Status::kNotSolved;
      result.error = termination.stopped() ? "cancelled" : planner->failure();
    }
  } catch (const std::exception& e) {
    result.status = PlanResult::Status::kBadRequest;
    result.error = e.what();
  }
  return result;
}

PlanningProblem buildPlanningProblem(const PlanRequest& request) {
  PlanningProblem problem;
  if (auto e = buildProblem(request, &problem); !e.empty()) throw std::invalid_argument(e);
  return problem;
}

policy::ValidationResult validatePlan(const PlanRequest& request, const policy::Policy& policy, int runs, std::uint64_t seed) {
  const PlanningProblem problem = buildPlanningProblem(request);
  ProblemSimulator sim(problem);
  return policy::validatePolicy(policy, sim, runs, seed);
}

}  // namespace ece::motion_planner
