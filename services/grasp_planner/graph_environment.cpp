#include "services/grasp_planner/graph_environment.hpp"

#include <algorithm>

namespace ece::grasp {
namespace {

constexpr double kBorderTolerance = 0.03;  // support this far behind a wall still counts as in front [m]

Eigen::Vector3d supportUp(const EceGraph& graph) {
  for (const EceNode& n : graph.nodes) {
    if (n.kind == EcKind::kSurface) return n.X_WN.linear().col(2);
  }
  return Eigen::Vector3d::UnitZ();
}

}  // namespace

robot::Environment motionEnvironment(const EceGraph& graph, const MotionCheckParams& p) {
  robot::Environment env;
  const Eigen::Vector3d up = supportUp(graph);
  const EceNode* support = nullptr;
  for (const EceNode& n : graph.nodes) {
    if (n.kind != EcKind::kSurface) continue;
    if (!support) support = &n;
    const Eigen::Vector3d n_up = n.X_WN.linear().col(2);
    robot::Obstacle o;
    o.name = n.id;
    o.kind = robot::Obstacle::Kind::kBox;
    // The hand region spans the surface's footprint (perception: the whole support).
    o.X_WO.linear() = n.hand_region.X_WB.linear();
    double lx = 2 * n.hand_region.half_extents_m.x(), ly = 2 * n.hand_region.half_extents_m.y();
    if (lx <= 0 || ly <= 0) {
      o.X_WO.linear() = n.X_WN.linear();
      lx = ly = n.extent_m > 0 ? n.extent_m : 2.0;
    }
    o.X_WO.translation() = n.X_WN.translation() - n_up * (p.slab_thickness_m / 2);
    o.size = Eigen::Vector3d(lx, ly, p.slab_thickness_m);
    env.obstacles.push_back(o);
  }
  const Eigen::Vector3d o_S = support ? Eigen::Vector3d(support->X_WN.translation()) : Eigen::Vector3d::Zero();
  for (const EceNode& n : graph.nodes) {
    if (n.kind != EcKind::kWall) continue;
    Eigen::Vector3d normal = n.X_WN.linear().col(2);  // into free space
    normal -= up * up.dot(normal);
    if (normal.norm() < 1e-6) continue;  // not a wall we can model
    normal.normalize();
    const Eigen::Vector3d along = normal.cross(up);  // (along, normal, up) right-handed
    Eigen::Vector3d foot = n.X_WN.translation();
    foot -= up * (foot - o_S).dot(up);  // onto the support plane
    double length = n.extent_m > 0 ? n.extent_m : 2 * n.hand_region.half_extents_m.x();
    if (length <= 0) length = 2.0;
    // A wall at the border of the support (all of the support in front of it: a bin's)
    // runs at least along the whole side: a camera sees part of a bin's near wall
    // (occlusion, grazing view), and the arm must not meet the rest. Our decision.
    if (support && support->hand_region.half_extents_m.x() > 0 && support->hand_region.half_extents_m.y() > 0) {
      const Eigen::Isometry3d& X = support->hand_region.X_WB;
      const Eigen::Vector3d& h = support->hand_region.half_extents_m;
      double lo = -length / 2, hi = length / 2, behind = 0.0;
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d corner = X * Eigen::Vector3d(c & 1 ? h.x() : -h.x(), c & 2 ? h.y() : -h.y(), 0.0);
        lo = std::min(lo, (corner - foot).dot(along));
        hi = std::max(hi, (corner - foot).dot(along));
        behind = std::max(behind, -(corner - foot).dot(normal));
      }
      if (behind <= kBorderTolerance) {
        foot += along * ((lo + hi) / 2);
        length = hi - lo;
      }
    }
    robot::Obstacle o;
    o.name = n.id;
    o.kind = robot::Obstacle::Kind::kBox;
    o.X_WO.linear().col(0) = along;
    o.X_WO.linear().col(1) = normal;
    o.X_WO.linear().col(2) = up;
    const double height = n.height_m > 0 ? n.height_m : p.wall_height_m;  // perception's, else the config's
    o.X_WO.translation() = foot - normal * (p.slab_thickness_m / 2) + up * (height / 2);
    o.size = Eigen::Vector3d(length, p.slab_thickness_m, height);
    env.obstacles.push_back(o);
  }
  return env;
}

robot::Environment armEnvironment(const EceGraph& graph, const HardwareConfig& hw) {
  robot::Environment env = motionEnvironment(graph, hw.motion_check);
  // The arm's way to the first hand pose must not meet the goods either: a joint move that
  // swept the hand through a crate's apples stopped the order on the force limit.
  for (const EceNode& n : graph.nodes) {
    if (n.kind != EcKind::kPile && n.kind != EcKind::kObject) continue;
    const OrientedBox& b = n.hand_region;
    if (!(b.half_extents_m.minCoeff() > 0.0)) continue;
    robot::Obstacle o;
    o.name = n.id;
    o.kind = robot::Obstacle::Kind::kBox;
    o.X_WO = b.X_WB;
    o.size = 2.0 * b.half_extents_m;
    env.obstacles.push_back(o);
  }
  const Eigen::Isometry3d X_BW = hw.arm.robot->X_WB.inverse();
  for (robot::Obstacle& o : env.obstacles) o.X_WO = X_BW * o.X_WO;
  return env;
}

}  // namespace ece::grasp
