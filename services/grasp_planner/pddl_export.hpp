#pragma once
// PDDL 2.1 export (Sec. 6.2.2, Alg. 8 line 7): the domain is fixed, the problem is the
// graph plus the model's probabilities for this request. Node ids are sanitised into PDDL
// names. See README.md "PDDL 2.1 export".

#include "common/core/result.hpp"
#include "common/ece_graph/ece_graph.hpp"
#include "services/grasp_planner/grasp_model.hpp"
#include "services/grasp_planner/strategy.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ece::grasp {

std::string exportPddlDomain();
// Fails on bad input with the message plan() would give ("empty ECE graph: no nodes", ...).
Result<std::string> exportPddlProblem(const EceGraph& graph, const GraspModel& model, const GraspRequest& request);
std::string pddlName(const std::string& node_id);
// What a `--pddl` flag does: writes both files, or fails with the reason.
Status writePddlFiles(const std::string& domain_path, const std::string& problem_path, const EceGraph& graph,
                      const GraspModel& model, const GraspRequest& request);

// What the service's --pddl does with each received graph: into `dir` (created if needed)
// the domain once and one problem per object type in the graph, with `end_effector`'s
// probabilities, named problem_<graph_number>_<type>.pddl. Returns the paths written and,
// per type that failed, "object_type \"<type>\": <why>"; fails only if `dir` cannot be made.
struct PddlWrite {
  std::vector<std::string> written;
  std::vector<std::string> failed;
};
Result<PddlWrite> writePddlForGraph(const std::string& dir, const EceGraph& graph, const GraspModel& model,
                                    const std::string& end_effector, std::uint64_t graph_number);

}  // namespace ece::grasp
