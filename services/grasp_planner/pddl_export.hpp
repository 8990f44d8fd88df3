#pragma once
// PDDL 2.1 export (Sec. 6.2.2, Alg. 8 line 7): the domain is fixed, the problem is the
// graph plus the model's probabilities for this request. Node ids are sanitised into PDDL
// names. See README.md "PDDL 2.1 export".

#include "common/ece_graph/ece_graph.hpp"
#include "services/grasp_planner/grasp_model.hpp"
#include "services/grasp_planner/strategy.hpp"

#include <string>

namespace ece::grasp {

std::string exportPddlDomain();
// Empty string with *error set on bad input.
std::string exportPddlProblem(const EceGraph& graph, const GraspModel& model, const GraspRequest& request,
                              std::string* error = nullptr);
std::string pddlName(const std::string& node_id);
// What a `--pddl` flag does: writes both files; "" on success, else the reason.
std::string writePddlFiles(const std::string& domain_path, const std::string& problem_path, const EceGraph& graph,
                           const GraspModel& model, const GraspRequest& request);

}  // namespace ece::grasp
