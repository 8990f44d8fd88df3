#pragma once
// The planner registry: every finished planner by name (rrt_connect, ompl_rrt_connect, cerrt,
// cet, ceet_b, ceet_e). planMotion and plannerNames() go through it.
#include "services/motion_planner/planner.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace ece::motion_planner {

using PlannerFactory = std::function<std::unique_ptr<Planner>(const PlanningProblem&, std::uint64_t)>;
// Finished planners only: rrt_connect, cerrt, cet, ceet_b, ceet_e, ompl_rrt_connect.
const std::map<std::string, PlannerFactory>& plannerRegistry();
// nullptr for an unknown name.
std::unique_ptr<Planner> makePlanner(const std::string& name, const PlanningProblem& problem, std::uint64_t seed);

}  // namespace ece::motion_planner
