#pragma once
// Test helper: the renderer's ground truth as a SceneGeometry, so the expected ECE graph
// comes from the scene file through the same buildGraph() the detector uses.

#include "common/render/ground_truth.hpp"
#include "services/perception/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace ece::perception::test {

inline SceneGeometry truthGeometry(const ece::render::GroundTruth& gt) {
  SceneGeometry g;
  g.support.X_WS = gt.support.X_WS;
  g.support.size = gt.support.size;
  const double zs = gt.support.height();
  for (const auto& w : gt.walls) {
    WallPlane p;
    p.inward_normal = w.inward_normal;
    p.offset = w.offset;
    const Eigen::Vector3d along = w.inward_normal.cross(Eigen::Vector3d::UnitZ()).normalized();
    // The detector only sees a wall next to the support surface: clip to that span.
    const Eigen::Vector3d c(w.face_centre.x(), w.face_centre.y(), zs);
    const double half = std::min(w.length / 2, gt.support.size.maxCoeff() / 2 + 0.15);
    const double shift = along.dot(gt.support.X_WS.translation() - c);
    const double mid = std::clamp(shift, -(w.length / 2 - half), w.length / 2 - half);
    p.p0 = c + along * (mid - half);
    p.p1 = c + along * (mid + half);
    p.top_z = zs + w.height;
    g.walls.push_back(p);
  }
  for (const auto& k : gt.corners) {
    Corner c;
    c.position = k.position;
    c.angle_deg = k.angle_deg;
    c.wall_a = k.wall_a;
    c.wall_b = k.wall_b;
    c.bisector =
        (gt.walls[std::size_t(k.wall_a)].inward_normal + gt.walls[std::size_t(k.wall_b)].inward_normal).normalized();
    g.corners.push_back(c);
  }
  for (const auto& e : gt.edges) g.edges.push_back({e.p0, e.p1, e.outward});
  for (const auto& p : gt.piles) {
    ObjectCluster c;
    const Rect2d r = pileRect(p.footprint_xy, gt.support.X_WS.linear().col(0).head<2>());
    c.box.X_WB.linear().col(0) = Eigen::Vector3d(r.axis_x.x(), r.axis_x.y(), 0);
    c.box.X_WB.linear().col(1) = Eigen::Vector3d(-r.axis_x.y(), r.axis_x.x(), 0);
    c.box.X_WB.linear().col(2) = Eigen::Vector3d::UnitZ();
    c.box.X_WB.translation() = Eigen::Vector3d(r.centre.x(), r.centre.y(), (p.bottom_z + p.top_z) / 2);
    c.box.half_extents_m = Eigen::Vector3d(r.size.x() / 2, r.size.y() / 2, (p.top_z - p.bottom_z) / 2);
    c.cardinality = p.count;
    c.object_type = ece::objectSpec(p.type).name;
    g.clusters.push_back(c);
  }
  return g;
}

inline double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

}  // namespace ece::perception::test
