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

policy::ValidationResult validatePlan(const PlanRequest& request, const policy::Policy& policy, int runs,
                                      std::uint64_t seed) {
  const PlanningProblem problem = planning::makePlanningProblem(request).value();
  ProblemSimulator sim(problem);
  return policy::validatePolicy(policy, sim, runs, seed);
}

}  // namespace ece::motion_planner
