#pragma once
// The bin-picking ECE graph of Fig. 6.14 (Ocado use case, Sec. 6.2.3): the bin bottom S,
// four walls W, four corners C and one pile P of `pile_cardinality` objects beside wall
// W0, with the bin tilted so the pile stays there. Edges from buildEdges(). Used by the
// tests, grasp_bench and the convert tests as a known scene.

#include "common/ece_graph/ece_graph.hpp"

#include <cstdint>
#include <string>

namespace ece::grasp {

EceGraph makeBinPickingGraph(int pile_cardinality = 10, const std::string& object_type = "tennis_ball_60g",
                             const HandParams& hand = HandParams{});

// A hostile but valid graph (issue 12): `nodes` nodes (1 % support surfaces S<i>, then
// walls W<i>, 90 deg corners C<i> and piles P<i> of tennis balls in turn) and `edges`
// directed edges between random distinct pairs, both directions, deterministic for a
// seed. At 1000 / 99 000 it is within the service's default max_graph_nodes /
// max_graph_edges: tests and grasp_bench --dense time the planner on it.
EceGraph makeDenseGraph(int nodes = 1000, int edges = 99000, std::uint64_t seed = 1);

}  // namespace ece::grasp
