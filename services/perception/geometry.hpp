#pragma once
// Detected environmental constraints as plain geometry (world frame W, z up, metres), and
// their conversion into the ECE graph (thesis Sec. 6.2.1). No PCL: the detector fills a
// SceneGeometry, tests fill one from the renderer's ground truth, and both go through the
// same buildGraph(), so a test compares perception, not two graph conventions.

#include "common/ece_graph/ece_graph.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace ece::perception {

struct SupportSurface {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // rectangle centre; z = plane normal (up)
  Eigen::Vector2d size = Eigen::Vector2d::Zero();          // full side lengths along X_WS x, y
  std::size_t inliers = 0;
  Eigen::Vector3d normal() const { return X_WS.linear().col(2); }
  double height() const { return X_WS.translation().z(); }
};

struct WallPlane {
  Eigen::Vector3d inward_normal = Eigen::Vector3d::UnitX();  // horizontal, into free space
  double offset = 0;                                         // inward_normal . p = offset on the face
  Eigen::Vector3d p0, p1;  // ends of the wall's foot on the support surface (p0 -> p1 along the wall)
  double top_z = 0;        // highest inlier
  // The fitted face's angle to the support on the free side (90 upright); the wall's frame
  // and foot line stay vertical-projected (README "Algorithm", step 4).
  double support_angle_deg = 90;
  std::size_t inliers = 0;
  double length() const { return (p1 - p0).norm(); }
};

struct Corner {
  Eigen::Vector3d position;  // on the support surface
  Eigen::Vector3d bisector;  // horizontal unit vector into free space
  double angle_deg = 90;     // free-space angle: 90 concave, 270 outside corner
  int wall_a = -1, wall_b = -1;
};

struct ConvexEdge {
  Eigen::Vector3d p0, p1;   // on the support surface
  Eigen::Vector3d outward;  // horizontal unit vector pointing off the surface
};

struct ObjectCluster {
  ece::OrientedBox box;  // z axis up, from the support surface to the top of the cluster
  std::size_t points = 0;
  double volume_m3 = 0;  // height-map volume above the support surface
  int cardinality = 1;
  std::string object_type;
};

struct SceneGeometry {
  SupportSurface support;
  std::vector<WallPlane> walls;
  std::vector<Corner> corners;
  std::vector<ConvexEdge> edges;
  std::vector<ObjectCluster> clusters;
};

// How EC regions and orientation sets R are drawn (Sec. 6.2.1 leaves this open).
struct GraphParams {
  ece::HandParams hand;
  int orientation_step_deg = 15;         // R is a subset of {0, step, 2 step, ...}
  double wall_yaw_tolerance_deg = 30;    // hand heading within this of "into the wall"
  double corner_yaw_tolerance_deg = 60;  // ... of "into the corner" (covers both walls' headings)
  double edge_yaw_tolerance_deg = 30;    // ... of "off the edge"
  double wall_region_depth_m = 0.05;     // palm-centre band in front of a wall / along an edge
  double corner_region_size_m = 0.10;    // square of palm centres in a corner
};

// Minimum-area enclosing rectangle of 2D points (convex hull + rotating calipers).
struct Rect2d {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis_x = Eigen::Vector2d::UnitX();  // unit; axis_y = perp(axis_x)
  Eigen::Vector2d size = Eigen::Vector2d::Zero();     // along axis_x, axis_y; size.x() >= size.y()
};
Rect2d minAreaRect(const std::vector<Eigen::Vector2d>& points);

// The footprint rectangle of a pile: aligned with the support surface's axes (x_axis) unless
// the minimum-area rectangle is much smaller (< 60 % of the area). Piles of round objects
// have many near-minimal rectangles with centres centimetres apart; the support axes make
// the box well defined (and match how bins are stocked), a rotated cube still gets a tight box.
Rect2d pileRect(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& support_x_axis);

// Corners between pairs of walls whose feet meet within max_gap_m, and convex edges: the
// sides of the support rectangle that no wall runs along (within side_tolerance_m).
void deriveCornersAndEdges(SceneGeometry& geometry, double max_gap_m = 0.08, double side_tolerance_m = 0.05);

// The ECE graph: one node per EC and cluster, then Eq. 6.2 edges via ece::buildEdges.
// Node ids: "surface", "wall_<i>", "corner_<i>", "edge_<i>", "pile_<i>" / "object_<i>".
ece::EceGraph buildGraph(const SceneGeometry& geometry, const GraphParams& params);

// Hand heading (yaw of the approach direction) of a horizontal direction, in degrees [0, 360).
double headingDeg(const Eigen::Vector3d& direction);
// {k * step : angular distance(k * step, centre) <= tolerance}, sorted.
std::vector<int> orientationSet(double centre_deg, double tolerance_deg, int step_deg);

}  // namespace ece::perception
