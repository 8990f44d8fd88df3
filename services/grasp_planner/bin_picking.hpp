#pragma once
// The bin-picking ECE graph of Fig. 6.14 (Ocado use case, Sec. 6.2.3): the bin bottom S,
// four walls W, four corners C and one pile P of `pile_cardinality` objects beside wall
// W0, with the bin tilted so the pile stays there. Edges from buildEdges(). Used by the
// tests, grasp_bench and the convert tests as a known scene.

#include "common/ece_graph/ece_graph.hpp"

#include <string>

namespace ece::grasp {

EceGraph makeBinPickingGraph(int pile_cardinality = 10, const std::string& object_type = "tennis_ball_60g",
                             const HandParams& hand = HandParams{});

}  // namespace ece::grasp
