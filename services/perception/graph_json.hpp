#pragma once
// JSON for the offline tool and logs: {"frame_id", "stamp_ns", "nodes": [{"id", "kind",
// "frame": {"xyz", "quat_wxyz"}, "hand_region": {"xyz", "quat_wxyz", "half_extents"},
// "orientations_deg", ...properties}], "edges": [[from, to], ...]}.

#include "common/ece_graph/ece_graph.hpp"

#include <string>

namespace ece::perception {

std::string toJson(const ece::EceGraph& graph, int indent = 2);

}  // namespace ece::perception
