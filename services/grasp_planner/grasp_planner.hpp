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

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ece::grasp {

// What a motion check found. kNoAnswer is not a verdict on the motion: the motion planner
// did not reply (busy, gone), so the strategy is neither feasible nor infeasible.
enum class MotionOutcome { kFeasible, kInfeasible, kNoAnswer };
struct MotionVerdict {
  MotionOutcome outcome = MotionOutcome::kFeasible;
  std::string reason;  // why not, for kInfeasible and kNoAnswer
  // Time spent waiting for another process (the motion planner): bounded by its own
  // timeouts, so plan() does not charge it to the SearchLimits.
  double waited_s = 0.0;
  // With an arm: the motion planner's joint path of its approach, from the home to
  // GraspStrategy::arm_q (both included); empty when none was planned.
  std::vector<std::vector<double>> arm_path;

  static MotionVerdict feasible() { return {}; }
  static MotionVerdict infeasible(std::string why) { return {MotionOutcome::kInfeasible, std::move(why), 0.0, {}}; }
  static MotionVerdict noAnswer(std::string why) { return {MotionOutcome::kNoAnswer, std::move(why), 0.0, {}}; }
};

// Called only for requests with check_motion.
using MotionChecker = std::function<MotionVerdict(const EceGraph&, const GraspStrategy&, const GraspRequest&)>;

// The planner's own rules for a graph, beyond the generic validate(EceGraph).
struct GraphRules {
  // The planner works in this frame (walls, surfaces and the hand's up are world
  // quantities); a graph in another frame is refused, not transformed.
  std::string world_frame = "world";
  // The grasp model saturates at 20 objects; larger counts are perception's estimates of
  // a full bin, and absurd ones (2^31 - 1) are garbage.
  int max_pile_cardinality = 1000;
};

// Budget of one enumerate() / plan(): the search, the candidate filters and the local
// part of the motion checks (collision sweeps); waiting for the motion planner's replies
// is bounded by the motion client's own timeouts instead.
struct SearchLimits {
  double time_limit_s = 1.0;
  std::int64_t max_expansions = 100000;  // search states taken off the frontier
};

class GraspPlanner {
 public:
  explicit GraspPlanner(PlannerConfig config);

  const PlannerConfig& config() const { return config_; }
  void setMotionChecker(MotionChecker checker) { motion_checker_ = std::move(checker); }
  void setGraphRules(GraphRules rules) { rules_ = std::move(rules); }
  const GraphRules& graphRules() const { return rules_; }
  void setSearchLimits(SearchLimits limits) { limits_ = limits; }
  const SearchLimits& searchLimits() const { return limits_; }

  // validate(EceGraph) plus the GraphRules: what a service checks when a graph arrives
  // (enumerate() checks it again). E.g. "header frame_id is \"camera\", but the grasp
  // planner plans in \"world\"", "nodes[4].orientations_deg is empty".
  Status checkGraph(const EceGraph& graph) const;

  // The whole pipeline: validate, search, filter, select, convert to a hybrid automaton.
  GraspPlanResult plan(const EceGraph& graph, const GraspRequest& request) const;

  // Every grasp strategy the symbolic search reaches (best path per (ECE, target)),
  // sorted best first: by probability, where candidates within the model's
  // probability_tolerance of a group's best rank by fewer steps, then larger margin to
  // walls (README.md "Search"); never empty on success. Fails on bad input, when nothing is
  // reachable, when the SearchLimits run out ("search budget exhausted after ...") or when
  // request.cancel() says so ("cancelled ..."), with the message plan() reports.
  Result<std::vector<GraspStrategy>> enumerate(const EceGraph& graph, const GraspRequest& request) const;

  // Sec. 7.2.3 geometric filter: ok if kept, else why not (e.g. a surface grasp of an
  // object within wall_clearance_m of a wall it does not use).
  Status geometricCheck(const EceGraph& graph, const GraspStrategy& strategy) const;

  // With an `arm:` in the hardware config: the arm configuration at the strategy's first hand
  // pose if the arm can follow the automaton's whole path without touching a wall or the
  // support with anything but the hand (details in grasp_planner.cpp), else why not: the
  // first pose missed and by how much, or the link and the obstacle. Without an arm: empty.
  Result<std::vector<double>> armCheck(const EceGraph& graph, const GraspStrategy& strategy,
                                       const GraspRequest& request) const;

  // CONVERT(pi) of Alg. 8.
  HybridAutomaton toHybridAutomaton(const EceGraph& graph, const GraspStrategy& strategy,
                                    const GraspRequest& request) const;

 private:
  struct ArmScene;  // what the arm check needs of a graph, built once per plan()
  Result<std::vector<double>> armCheck(ArmScene& scene, const EceGraph& graph, const GraspStrategy& strategy,
                                       const GraspRequest& request, std::string* joint_move_clash,
                                       int random_starts = -1) const;  // < 0: arm.ik_attempts - 1
  std::vector<GraspStrategy> besideCentre(const EceGraph& graph, const GraspStrategy& g,
                                          const GraspRequest& request) const;
  Result<std::vector<std::vector<double>>> armPath(ArmScene& scene, const GraspStrategy& strategy,
                                                   const std::vector<std::vector<double>>& planned) const;

  // First-pose configurations of strategies that passed the arm check, most recent first:
  // IK starts for the next checks (see armCheck()). Shared so that the planner stays copyable.
  struct ArmSeeds;
  std::shared_ptr<ArmSeeds> arm_seeds_;

  PlannerConfig config_;
  MotionChecker motion_checker_;
  GraphRules rules_;
  SearchLimits limits_;
};

}  // namespace ece::grasp
