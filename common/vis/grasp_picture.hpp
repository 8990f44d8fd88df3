#pragma once
// A picture of one grasp decision for people: the camera image (depth as grey), the ECE
// graph drawn into it and the chosen strategy's hand path, written as PNG.
//
//   GraspPictureStrategy s{{"surface", "wall_0", "pile_2"}, handPath(automaton)};
//   Status st = writeGraspPicture("order_1.png", cloud, X_W_camera, graph, s, "tennis_ball_60g  p=0.95");
//   if (!st) report(st.error());   // "cloud: not organized (height 1, width 5000) ..."
//
// Frames: the cloud is organized and in the camera's optical frame C (z forward, x right,
// y down); X_W_camera places C in the world frame W of the graph and the hand path.
// OpenCV is used in the .cpp only.

#include "common/core/result.hpp"
#include "common/ece_graph/ece_graph.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "common/pointcloud/point_cloud.hpp"

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace ece::vis {

// Pinhole intrinsics [px]: pixel (u, v) = (fx x/z + cx, fy y/z + cy) of a point in C.
struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// The intrinsics of the camera that produced an organized cloud, by least squares over its
// valid points (a cloud message carries no intrinsics, but every point of an organized
// cloud sits on its pixel's ray). Fails on an unorganized or degenerate cloud.
Result<PinholeIntrinsics> fitIntrinsics(const PointCloud& cloud);

// The pixel of a point in C; nullopt behind (or at) the camera plane.
std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& K, const Eigen::Vector3d& p_C);

// What the picture shows of the chosen strategy.
struct GraspPictureStrategy {
  // ECE node ids of the strategy's steps, in order ("free" and ids missing from the graph
  // are skipped): drawn highlighted, consecutive ones joined.
  std::vector<std::string> node_ids;
  // Hand positions (world) in the order the hand passes them: drawn as a polyline with arrows.
  std::vector<Eigen::Vector3d> hand_path_W;
};

// The hand positions a grasp automaton passes through, following its regular switches from
// the initial mode (the first one out of each mode, safety switches skipped): the absolute
// goals of cartesian_move controllers, and from there the relative moves chained on
// (guarded_move goals, slide desired_displacement direction times desired_distance),
// at their commanded length (a guarded move that meets contact stops earlier). A joint move
// makes the position unknown until the next absolute goal. Empty without absolute goals.
std::vector<Eigen::Vector3d> handPath(const HybridAutomaton& ha);

// Writes the picture (the cloud's size, PNG): grey depth (near = bright, invalid black);
// pixels whose point lies in a node's hand_region tinted by kind (surface green, wall blue,
// corner magenta, edge yellow, pile red, object orange; strategy nodes brighter and
// outlined); the graph's edges as thin lines between node frame origins; each node labelled
// at its origin (id, and the cardinality of piles/objects); the hand path; and `caption`
// in a bar across the top (wrapped to the width). Fails, naming what is wrong, on an empty
// or unorganized cloud, a cloud whose intrinsics cannot be fitted, a non-finite
// X_W_camera, or a path that is not a writable *.png file.
Status writeGraspPicture(const std::string& png_path, const PointCloud& cloud, const Eigen::Isometry3d& X_W_camera,
                         const EceGraph& graph, const GraspPictureStrategy& strategy, const std::string& caption);

}  // namespace ece::vis
