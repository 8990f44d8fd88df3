#pragma once
// Ground truth of a scene, computed from the scene description only (never from a
// rendering), in the world frame. It is what the detector must find.

#include "common/render/scene.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace ece::render {

// The support surface: a horizontal rectangle (bin floor, table top or ground).
struct SupportTruth {
  std::string source;      // "bin:<name>", "table:<name>", "ground"
  Eigen::Isometry3d X_WS;  // centre of the rectangle, z = normal (up)
  Eigen::Vector2d size;    // full side lengths along X_WS x, y (0,0 for the ground)
  Eigen::Vector3d normal() const { return X_WS.linear().col(2); }
  double height() const { return X_WS.translation().z(); }
};

// A wall face adjacent to the support surface: plane n . p = offset with n the inward normal.
struct WallTruth {
  std::string name;
  Eigen::Vector3d inward_normal;
  double offset = 0;
  Eigen::Vector3d face_centre;  // centre of the visible face above the support surface
  double length = 0, height = 0;
};

struct CornerTruth {
  Eigen::Vector3d position;  // on the support surface
  double angle_deg = 90;     // free-space angle between the two walls
  int wall_a = -1, wall_b = -1;
};

// A convex boundary of the support surface (an open table side).
struct EdgeTruth {
  Eigen::Vector3d p0, p1;   // end points on the support surface
  Eigen::Vector3d outward;  // horizontal, pointing off the surface
};

struct PileTruth {
  std::string name;  // pile name, or "object_<i>" for an ungrouped object
  ObjectType type = ObjectType::kTennisBall;
  int count = 0;
  std::vector<Eigen::Vector2d> footprint_xy;  // points on the objects' outline (world xy)
  double bottom_z = 0, top_z = 0;
};

struct GroundTruth {
  SupportTruth support;
  std::vector<WallTruth> walls;
  std::vector<CornerTruth> corners;
  std::vector<EdgeTruth> edges;
  std::vector<PileTruth> piles;
};

// Rules: the support is the bin or table holding the first object (else the first bin,
// else the first table, else the ground). A bin contributes its four inner wall faces and
// four 90 deg corners. A table contributes an edge per side unless a scene wall stands
// within 3 cm of that side (then a wall, and 90 deg corners between two walled sides).
GroundTruth groundTruth(const Scene& scene);

}  // namespace ece::render
