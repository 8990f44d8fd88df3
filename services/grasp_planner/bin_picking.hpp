#pragma once
// The bin-picking ECE graph of Fig. 6.14 (Ocado use case, Sec. 6.2.3): the bin bottom S,
// four walls W, four corners C and one pile P of `pile_cardinality` objects beside wall
// W0, with the bin tilted so the pile stays there. Edges from buildEdges(). Used by the
// tests, grasp_bench and the convert tests as a known scene, and by predictOrderAttempts()
// (Table 6.3's R from the grasp model, grasp_model_bench).

#include "common/core/result.hpp"
#include "common/ece_graph/ece_graph.hpp"
#include "services/grasp_planner/strategy.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ece::grasp {

EceGraph makeBinPickingGraph(int pile_cardinality = 10, const std::string& object_type = "tennis_ball_60g",
                             const HandParams& hand = HandParams{});

class GraspPlanner;

// Table 6.3's measure predicted from the grasp model alone: R, the expected grasp attempts
// to pick and place `items` objects of one type from a pile of `initial_pile` in the Fig.
// 6.14 bin. Each attempt is the planner's best strategy on makeBinPickingGraph(n) (symbolic,
// `request` gives the end-effector and the hand orientation) and succeeds with its
// probability p(n); a success holds two objects with the end-effector's multi_object_rate
// (decision: two, the fewest a multi-object grasp holds), else one. As in Sec. 6.2.3, a
// grasp of more objects than the order still needs is dropped back into the pile.
struct OrderPrediction {
  double attempts = 0.0;                     // R
  std::vector<double> success_by_remaining;  // p(n) for n = initial_pile, initial_pile - 1, ...
  std::string first_strategy;                // the first attempt's GraspStrategy::describe()
};
Result<OrderPrediction> predictOrderAttempts(const GraspPlanner& planner, const GraspRequest& request, int items,
                                             int initial_pile);

// A hostile but valid graph (issue 12): `nodes` nodes (1 % support surfaces S<i>, then
// walls W<i>, 90 deg corners C<i> and piles P<i> of tennis balls in turn) and `edges`
// directed edges between random distinct pairs, both directions, deterministic for a
// seed. At 1000 / 99 000 it is within the service's default max_graph_nodes /
// max_graph_edges: tests and grasp_bench --dense time the planner on it.
EceGraph makeDenseGraph(int nodes = 1000, int edges = 99000, std::uint64_t seed = 1);

}  // namespace ece::grasp
