#include "services/motion_planner/motion_planner.hpp"

#include "services/motion_planner/planners.hpp"

namespace ece::motion_planner {

std::vector<std::string> plannerNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : plannerRegistry()) names.push_back(name);
  return names;
}

PlanResult planMotion(const PlanRequest& request) {
  PlanResult result;
  if (plannerRegistry().count(request.planner) == 0) {
    std::string names;
    for (const auto& n : plannerNames()) names += (names.empty() ? "" : ", ") + n;
    result.error = "planner '" + request.planner + "' is not known (known: " + names + ")";
    return result;
  }
  Result<PlanningProblem> problem = planning::makePlanningProblem(request);
  if (!problem) {
    result.error = problem.error();
    return result;
  }
  try {
    auto planner = makePlanner(request.planner, *problem, request.seed);
    if (std::string why = checkStartAndGoal(*problem, planner->plansFromBelief(), request.seed); !why.empty()) {
      result.error = why;
      return result;
    }
    const long per_node = planner->valuesPerNode();
    bool tree_full = false;
    const auto stop = [&] {
      if (request.cancel && request.cancel()) return true;
      tree_full = request.max_tree_values > 0 && planner->stats().nodes * per_node > request.max_tree_values;
      return tree_full;
    };
    const Termination termination(request.time_limit_s, -1, stop);
    planner->setup();
    const bool ok = planner->solve(termination);
    result.time_s = termination.elapsed();
    result.stats = planner->stats();
    if (ok) {
      result.status = PlanResult::Status::kSolved;
      result.policy = planner->policy();
      result.success_probability = policy::successProbability(result.policy);
    } else {
      result.status = PlanResult::Status::kNotSolved;
      if (tree_full) {
        result.error =
            "tree reached " + std::to_string(result.stats.nodes) + " nodes x " + std::to_string(per_node) +
            " values (particles x dof), more than max_tree_values = " + std::to_string(request.max_tree_values);
      } else {
        result.error = termination.stopped() ? "cancelled" : planner->failure();
      }
    }
  } catch (const std::exception& e) {
    result.status = PlanResult::Status::kBadRequest;
    result.error = e.what();
  }
  return result;
}

policy::ValidationResult validatePlan(const PlanRequest& request, const policy::Policy& policy, int runs,
                                      std::uint64_t seed) {
  const PlanningProblem problem = planning::makePlanningProblem(request).value();
  ProblemSimulator sim(problem);
  return policy::validatePolicy(policy, sim, runs, seed);
}

}  // namespace ece::motion_planner
