// Phase 4 of the general mode: objects and piles above the support surface (README
// "Algorithm", step 7): Euclidean clusters, their boxes, height-map volume and cardinality.
// One of the PCL translation units (clustering).
#include "services/perception/detector_internal.hpp"

#include "common/core/object_catalog.hpp"
#include "services/perception/geometry.hpp"

#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <unordered_map>

namespace ece::perception::detail {

namespace {

std::vector<std::vector<int>> euclideanClusters(const Points& pts, const std::vector<int>& idx,
                                                const DetectorConfig& cfg) {
  std::vector<std::vector<int>> out;
  if (idx.size() < cfg.min_cluster_points) return out;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i) (*cloud)[i].getVector3fMap() = pts[std::size_t(idx[i])];
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(cfg.cluster_tolerance_m);
  ec.setMinClusterSize(int(cfg.min_cluster_points));
  ec.setMaxClusterSize(int(idx.size()));
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  for (const auto& f : found) {
    std::vector<int> c;
    for (int i : f.indices) c.push_back(idx[std::size_t(i)]);
    out.push_back(std::move(c));
  }
  return out;
}

// Deterministic order: piles/objects by position so that ids are stable between frames.
void sortClusters(std::vector<ObjectCluster>& c) {
  std::sort(c.begin(), c.end(), [](const ObjectCluster& a, const ObjectCluster& b) {
    const Eigen::Vector3d pa = a.box.X_WB.translation(), pb = b.box.X_WB.translation();
    return pa.x() < pb.x() || (pa.x() == pb.x() && pa.y() < pb.y());
  });
}

}  // namespace

ObjectCluster makeCluster(const Points& pts, const std::vector<int>& idx, const SupportSurface& s,
                          const DetectorConfig& cfg, const DetectOptions& opt) {
  ObjectCluster c;
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> h;
  for (int i : idx) {
    xy.push_back(pts[std::size_t(i)].head<2>().cast<double>());
    h.push_back(heightAbove(s, pts[std::size_t(i)]));
  }
  const Rect2d r = pileRect(xy, s.X_WS.linear().col(0).head<2>());
  // The 97th percentile ignores noise spikes but loses < 1 mm on a sphere's cap.
  const double top = percentile(h, 0.97);
  const double zs = s.height();
  c.box.X_WB.linear().col(0) = Eigen::Vector3d(r.axis_x.x(), r.axis_x.y(), 0);
  c.box.X_WB.linear().col(1) = Eigen::Vector3d(-r.axis_x.y(), r.axis_x.x(), 0);
  c.box.X_WB.linear().col(2) = kUp;
  c.box.X_WB.translation() = Eigen::Vector3d(r.centre.x(), r.centre.y(), zs + top / 2);
  c.box.half_extents_m = Eigen::Vector3d(r.size.x() / 2, r.size.y() / 2, top / 2);
  if (c.box.X_WB.linear().determinant() < 0) c.box.X_WB.linear().col(1) *= -1.0;
  c.points = idx.size();
  // Height-map volume: what a top-down sensor sees of the pile, per grid cell the highest point.
  std::unordered_map<std::int64_t, double> cells;
  const double cell = cfg.heightmap_cell_m;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    double& v = cells[gridKey(xy[k].x(), xy[k].y(), cell)];
    v = std::max(v, std::min(h[k], top));
  }
  for (const auto& [k, v] : cells) c.volume_m3 += v * cell * cell;
  c.object_type = opt.object_type.value_or(cfg.object_type);
  const auto type = ece::objectTypeFromString(c.object_type);
  if (opt.pile_cardinality) {
    c.cardinality = *opt.pile_cardinality;
  } else if (cfg.pile_cardinality > 0) {
    c.cardinality = cfg.pile_cardinality;
  } else if (!type) {
    c.cardinality = 1;  // unknown type: the measured box is all there is
  } else {
    // Height-map volume of one resting object: a spheroid shows its upper half over a
    // cylinder of its lower half's height, (5/3) pi a^2 c; a cylinder or cube its full volume.
    const ece::ObjectSpec& spec = ece::objectSpec(*type);
    const double one = spec.shape == ece::ObjectShape::kSpheroid
                           ? 5.0 / 3.0 * kPi * spec.radius_m * spec.radius_m * spec.half_height_m
                           : spec.volume_m3();
    c.cardinality = std::max(1, int(std::lround(c.volume_m3 / one)));
  }
  return c;
}

// What is left above the support surface, inside it, clear of the walls.
Objects findObjects(const Points& pts, const std::vector<int>& above, const SceneGeometry& g, const DetectorConfig& cfg,
                    const DetectOptions& opt) {
  const SupportSurface& S = g.support;
  const RectTest inS(S);
  Objects out;
  std::vector<int> obj;
  for (int i : above) {
    const Eigen::Vector3f& p = pts[std::size_t(i)];
    const double h = heightAbove(S, p);
    if (h < cfg.object_min_height_m || h > cfg.max_object_height_m) continue;
    if (inS(p.cast<double>()) > -0.002) continue;
    // On a wall's face or behind it, over the wall's length (not the whole half-space
    // behind its plane: a wall at one side of a table does not hide what stands elsewhere).
    bool near_wall = false;
    for (const WallPlane& w : g.walls) {
      const Eigen::Vector3d along = (w.p1 - w.p0).normalized();
      const double t = along.dot(p.cast<double>() - w.p0);
      if (w.inward_normal.dot(p.cast<double>()) - w.offset < cfg.wall_clearance_m && t > -cfg.wall_clearance_m &&
          t < w.length() + cfg.wall_clearance_m)
        near_wall = true;
    }
    if (!near_wall) obj.push_back(i);
  }
  for (const auto& c : euclideanClusters(pts, obj, cfg)) out.clusters.push_back(makeCluster(pts, c, S, cfg, opt));
  sortClusters(out.clusters);
  out.points = obj.size();
  return out;
}

}  // namespace ece::perception::detail
