#include "services/motion_planner/registry.hpp"

#include "services/motion_planner/planners.hpp"

namespace ece::motion_planner {

const std::map<std::string, PlannerFactory>& plannerRegistry() {
  static const std::map<std::string, PlannerFactory> registry = {
      {"rrt_connect",
       [](const PlanningProblem& p, std::uint64_t s) -> std::unique_ptr<Planner> {
         return std::make_unique<RrtConnectPlanner>(p, s);
       }},
      {"ompl_rrt_connect",
       [](const PlanningProblem& p, std::uint64_t s) -> std::unique_ptr<Planner> {
         return std::make_unique<OmplRrtConnectPlanner>(p, s);
       }},
      {"cerrt",
       [](const PlanningProblem& p, std::uint64_t s) -> std::unique_ptr<Planner> {
         return std::make_unique<CerrtPlanner>(p, s, false);
       }},
      {"cet",
       [](const PlanningProblem& p, std::uint64_t s) -> std::unique_ptr<Planner> {
         return std::make_unique<CerrtPlanner>(p, s, true);
       }},
      {"ceet_b",
       [](const PlanningProblem& p, std::uint64_t s) -> std::unique_ptr<Planner> {
         return std::make_unique<CeetPlanner>(p, s, true);
       }},
      {"ceet_e",
       [](const PlanningProblem& p, std::uint64_t s) -> std::unique_ptr<Planner> {
         return std::make_unique<CeetPlanner>(p, s, false);
       }},
      {"concerrt",
       [](const PlanningProblem& p, std::uint64_t s) -> std::unique_ptr<Planner> {
         return std::make_unique<ConcerrtPlanner>(p, s, false);
       }},
      {"concet",
       [](const PlanningProblem& p, std::uint64_t s) -> std::unique_ptr<Planner> {
         return std::make_unique<ConcerrtPlanner>(p, s, true);
       }},
  };
  return registry;
}

std::unique_ptr<Planner> makePlanner(const std::string& name, const PlanningProblem& problem, std::uint64_t seed) {
  const auto& r = plannerRegistry();
  auto it = r.find(name);
  if (it == r.end()) return nullptr;
  return it->second(problem, seed);
}

}  // namespace ece::motion_planner
