#pragma once
// ECE grasp planner (thesis Alg. 8, Sec. 6.2.2, 7.2.3): ECE graph -> grasp strategy ->
// hybrid automaton. Domain library, no DDS. A service main is a thin shell around:
//
//   auto cfg = ece::grasp::loadPlannerConfig("config/grasp_model.yaml", "config/hardware.yaml");
//   if (!cfg.config) { report(cfg.error); }
//   ece::grasp::GraspPlanner planner(*cfg.config);
//   planner.setMotionChecker(...);                  // optional: asks the motion planner
//   ece::grasp::GraspRequest req;                   // object_type, end_effector, mode, ...
//   ece::grasp::GraspPlanResult r = planner.plan(graph, req);
//   if (!r.success) { reply_failure(r.error); }     // r.error names the problem
//   else { reply(r.strategy, r.automaton); }        // ece::toXml(r.automaton) for Soma
//
// plan() never throws for bad input: an empty graph, no graspable node, edges to missing
// nodes, NaN frames, an unknown object type or end-effector all come back as
// success = false with a message.
//
// The other headers: config.hpp (PlannerConfig and its YAML), strategy.hpp (request,
// strategy, result), grasp_model.hpp (success model), pddl_export.hpp (the same problem in
// PDDL 2.1 for external planners), bin_picking.hpp (the Fig. 6.14 graph of tests and bench).

#include "common/core/result.hpp"
#include "common/ece_graph/ece_graph.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "services/grasp_planner/config.hpp"
#include "services/grasp_planner/strategy.hpp"

#include <functional>
#include <string>
#include <vector>

namespace ece::grasp {

// Returns "" when the strategy's motion is feasible, else the reason (e.g. the motion
// planner's answer). Called only for requests with check_motion.
using MotionChecker = std::function<std::string(const EceGraph&, const GraspStrategy&, const GraspRequest&)>;

class GraspPlanner {
 public:
  explicit GraspPlanner(PlannerConfig config);

  const PlannerConfig& config() const { return config_; }
  void setMotionChecker(MotionChecker checker) { motion_checker_ = std::move(checker); }

  // The whole pipeline: validate, search, filter, select, convert to a hybrid automaton.
  GraspPlanResult plan(const EceGraph& graph, const GraspRequest& request) const;

  // Every grasp strategy the symbolic search reaches (best path per (ECE, target)),
  // sorted best first; never empty on success. Fails on bad input or when nothing is
  // reachable, with the message plan() reports.
  Result<std::vector<GraspStrategy>> enumerate(const EceGraph& graph, const GraspRequest& request) const;

  // Sec. 7.2.3 geometric filter: ok if kept, else why not (e.g. a surface grasp of an
  // object within wall_clearance_m of a wall it does not use).
  Status geometricCheck(const EceGraph& graph, const GraspStrategy& strategy) const;

  // CONVERT(pi) of Alg. 8.
  HybridAutomaton toHybridAutomaton(const EceGraph& graph, const GraspStrategy& strategy,
                                    const GraspRequest& request) const;

 private:
  PlannerConfig config_;
  MotionChecker motion_checker_;
};

}  // namespace ece::grasp
