#include "services/perception/point_labels.hpp"

#include <cmath>

namespace ece::perception {

std::vector<int> assignPoints(const ece::PointCloud& cloud, const Detection& r, const DetectorConfig& cfg) {
  std::vector<int> out(cloud.points.size(), -1);
  if (!r.graph) return out;
  const SceneGeometry& g = r.geometry;
  // buildGraph's node order: surface, walls, corners, edges, clusters.
  const int first_wall = 1;
  const int first_cluster = 1 + int(g.walls.size() + g.corners.size() + g.edges.size());
  const Eigen::Isometry3d S_inv = g.support.X_WS.inverse();
  const double band = 2 * cfg.plane_distance_m;
  std::vector<Eigen::Isometry3d> B_inv;
  for (const ObjectCluster& c : g.clusters) B_inv.push_back(c.box.X_WB.inverse());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = r.X_W_sensor * p.cast<double>();
    const Eigen::Vector3d s = S_inv * q;
    int label = std::abs(s.z()) < band && std::abs(s.x()) <= g.support.size.x() / 2 &&
                        std::abs(s.y()) <= g.support.size.y() / 2
                    ? 0
                    : -1;
    for (std::size_t k = 0; k < g.clusters.size() && label < 0; ++k) {
      const Eigen::Vector3d b = B_inv[k] * q;
      if ((b.cwiseAbs().array() <= g.clusters[k].box.half_extents_m.array() + 0.003).all())
        label = first_cluster + int(k);
    }
    for (std::size_t k = 0; k < g.walls.size() && label < 0; ++k) {
      const WallPlane& w = g.walls[k];
      const Eigen::Vector3d along = (w.p1 - w.p0).normalized();
      const double t = along.dot(q - w.p0);
      if (std::abs(w.inward_normal.dot(q) - w.offset) < band && t >= 0 && t <= w.length() && q.z() <= w.top_z + 0.01)
        label = first_wall + int(k);
    }
    out[i] = label;
  }
  return out;
}

}  // namespace ece::perception
