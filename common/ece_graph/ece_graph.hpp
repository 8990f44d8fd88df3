#pragma once
// Domain representation of the ECE graph (thesis Sec. 6.2.1, Eq. 6.2, Alg. 8).
// Plain C++/Eigen, no DDS: perception builds it, the grasp planner searches it, and the
// wire message ece::msg::EceGraph (idl/EceGraph.idl) mirrors it field by field.
//
// Frames: everything is expressed in the world frame W (z up, against gravity), metres
// and radians unless a name says otherwise.

#include "common/core/result.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ece {

// The kinds of approximated ECE a node can stand for (Sec. 6.2.1, Fig. 6.14).
enum class EcKind : std::uint8_t { kSurface = 0, kWall = 1, kCorner = 2, kEdge = 3, kPile = 4, kObject = 5 };

// "surface", "wall", "corner", "edge", "pile", "object" (the names used in JSON and docs).
const char* toString(EcKind kind);
std::optional<EcKind> ecKindFromString(const std::string& name);

// An oriented bounding box: centre and axes given by X_WB, half side lengths along B's axes.
struct OrientedBox {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();
};

// True iff the two boxes overlap (separating-axis test; touching counts as overlap).
bool intersects(const OrientedBox& a, const OrientedBox& b);

// One approximated ECE  ~Y = {obb, R} (Sec. 6.2.1).
struct EceNode {
  std::string id;  // unique within a graph, e.g. "wall_0"
  EcKind kind = EcKind::kSurface;
  // X_WN: the EC's frame; its z axis is the EC normal (pointing into free space:
  // up for a support surface, into the bin for a wall, along the bisector for a corner).
  Eigen::Isometry3d X_WN = Eigen::Isometry3d::Identity();
  // obb: the hand positions (palm centre) from which this EC can be exploited.
  OrientedBox hand_region;
  // R: allowed hand orientations, as yaw of the hand about world z in whole degrees,
  // sorted and unique, each in [0, 360). A discrete set so that Eq. 6.2's R_i ∩ R_j is exact.
  std::vector<int> orientations_deg;
  // Properties (meaningful for some kinds only; NaN / 0 / "" when not applicable).
  double corner_angle_deg = 0.0;  // corner: 90 concave, 180 single wall, 270 outside corner
  int pile_cardinality = 0;       // pile/object: number of objects (1 for a single object)
  std::string object_type;        // pile/object: e.g. "tennis_ball_60g" (Table 6.1)
  double extent_m = 0.0;          // surface/wall/edge: largest side length of the EC
  double height_m = 0.0;          // wall: its top above the support (what the arm must clear); 0 = unknown
  // wall: the measured angle between its face and the support, on the free side (90 upright,
  // more where it leans back, as a bin's sloped side); 0 = unknown.
  double support_angle_deg = 0.0;
};

struct EceEdge {
  std::uint32_t from = 0;  // index into EceGraph::nodes
  std::uint32_t to = 0;
};

struct EceGraph {
  std::string frame_id = "world";
  std::int64_t stamp_ns = 0;  // when the underlying sensor data was taken
  std::vector<EceNode> nodes;
  std::vector<EceEdge> edges;

  // Index of the node with this id, or nullopt.
  std::optional<std::size_t> find(const std::string& id) const;
  bool hasEdge(std::size_t from, std::size_t to) const;
};

// End-effector parameters that decide connectivity (Eq. 6.2 depends on the hand).
struct HandParams {
  double hand_width_m = 0.10;  // palm width
  double finger_length_m = 0.10;
};

// Eq. 6.2: an edge i→j (i ≠ j) iff obb_i ∩ obb_j ≠ ∅ and R_i ∩ R_j ≠ ∅.
// The boxes are inflated by half the hand width so that connectivity depends on the hand.
// Replaces graph.edges.
void buildEdges(EceGraph& graph, const HandParams& hand);

// Validation at the boundary: ok when the graph is well-formed,
// otherwise a message naming the first offending field (e.g. "nodes[3].X_WN is not finite",
// "edges[2].to = 9 refers to a missing node (graph has 4 nodes)", "edges[7] duplicates
// edges[2] (P -> W0)": the edges are a set, Eq. 6.2).
Status validate(const EceGraph& graph);

}  // namespace ece
