#pragma once
// ece_motion_planner: belief-space contact planners on a URDF robot (no DDS). The request,
// result, parameters and scenes are common/planning's (clients build requests without
// linking any planner); this library plans them.
//
//   PlanRequest req = ece::planning::loadScene("deploy/scenes/grasping-pomdp").value().request;
//   req.planner = "ceet_b"; req.time_limit_s = 10; req.seed = 1;
//   PlanResult r = planMotion(req);
//   if (r.status == PlanResult::Status::kBadRequest) report(r.error);   // names the field
//   else if (r.solved()) use(r.policy);                                  // chain of beliefs/actions
//   ValidationResult v = validatePlan(req, r.policy, 100, 7);            // Monte-Carlo replay
//
// planMotion never throws for bad input: an unknown planner and everything
// makePlanningProblem rejects come back as kBadRequest with a message.
// Planners: rrt_connect, ompl_rrt_connect, cerrt, cet, ceet_b, ceet_e (conformant), concerrt, concet
// (contingent) -- plannerNames().
#include "common/planning/request.hpp"
#include "common/policy/policy.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ece::motion_planner {

using planning::PlannerParams;
using planning::PlannerStats;
using planning::PlanningProblem;
using planning::PlanRequest;
using planning::PlanResult;

// Checks the planner name against the registry, validates the request once
// (planning::makePlanningProblem) and plans.
PlanResult planMotion(const PlanRequest& request);

// Replays `policy` `runs` times with fresh start samples and motion noise from the request's
// sigma_init / sigma_motion; success = every action valid with the expected contact state
// and the final configuration within epsilon_goal of q_goal. For tests and benchmarks:
// throws ece::Error when the request does not pass makePlanningProblem.
policy::ValidationResult validatePlan(const PlanRequest& request, const policy::Policy& policy, int runs,
                                      std::uint64_t seed);

std::vector<std::string> plannerNames();

}  // namespace ece::motion_planner
