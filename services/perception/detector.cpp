// The detector's pipeline: input filtering, gravity, then the phases of the general or the
// known-bin mode (detector_internal.hpp lists them and their files). PCL here: the voxel
// grid and the RANSAC baseline; the phases include what they use.
#include "services/perception/detector.hpp"

#include "common/core/object_catalog.hpp"
#include "services/perception/detector_internal.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <numeric>
#include <sstream>

namespace ece::perception {

using detail::kPi;
using detail::kUp;
using detail::PlaneModel;
using detail::Points;

const char* toString(DetectError e) {
  switch (e) {
    case DetectError::kNone: return "none";
    case DetectError::kEmptyCloud: return "empty_cloud";
    case DetectError::kUnknownFrame: return "unknown_frame";
    case DetectError::kNoSupportSurface: return "no_support_surface";
    case DetectError::kNoObject: return "no_object";
    case DetectError::kNoBin: return "no_bin";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;

// Sensor points -> world, with decimation, range and crop filters.
Points prepare(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS, int stride, const DetectorConfig& cfg) {
  Points out;
  const Eigen::Matrix3f R = X_WS.linear().cast<float>();
  const Eigen::Vector3f t = X_WS.translation().cast<float>();
  const float r2 = float(cfg.max_range_m * cfg.max_range_m);
  const Eigen::Vector3f lo = cfg.crop_min_W.cast<float>(), hi = cfg.crop_max_W.cast<float>();
  auto take = [&](const Eigen::Vector3f& p) {
    if (!p.allFinite() || p.squaredNorm() > r2) return;
    const Eigen::Vector3f q = R * p + t;
    if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) return;
    out.push_back(q);
  };
  if (cloud.organized()) {
    const std::uint32_t s = std::uint32_t(std::max(1, stride));
    out.reserve(std::size_t(cloud.width / s + 1) * (cloud.height / s + 1));
    for (std::uint32_t v = 0; v < cloud.height; v += s)
      for (std::uint32_t u = 0; u < cloud.width; u += s) take(cloud.at(u, v));
    return out;
  }
  out.reserve(cloud.points.size());
  for (const auto& p : cloud.points) take(p);
  if (cfg.voxel_leaf_m > 0 && out.size() > 1000) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
    in->resize(out.size());
    for (std::size_t i = 0; i < out.size(); ++i) (*in)[i].getVector3fMap() = out[i];
    pcl::PointCloud<pcl::PointXYZ> filtered;
    pcl::VoxelGrid<pcl::PointXYZ> vg;
    vg.setInputCloud(in);
    const float leaf = float(cfg.voxel_leaf_m);
    vg.setLeafSize(leaf, leaf, leaf);
    vg.filter(filtered);
    out.clear();
    for (const auto& p : filtered) out.push_back(p.getVector3fMap());
  }
  return out;
}

}  // namespace

struct Detector::Impl {
  DetectorConfig cfg;

  Detection run(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS_in, const DetectOptions& opt) const;
  bool estimateUp(const ece::PointCloud& cloud, Eigen::Isometry3d& X_WS, std::string& why, std::string& up_choice) const;
  void general(const Points& pts, const Eigen::Vector3d& sensor_W, const DetectOptions& opt, Detection& r) const;
  void knownBin(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS, const DetectOptions& opt,
                Detection& r) const;
};

Detector::Detector(DetectorConfig config) : impl_(std::make_unique<Impl>()) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw ece::Error(what);
  };
  need(config.organized_stride >= 1, "input.organized_stride: must be >= 1");
  need(config.plane_distance_m > 0, "planes.distance_m: must be > 0");
  need(config.ransac_points >= 10, "planes.ransac_points: must be >= 10");
  need(config.ransac_iterations >= 1, "planes.ransac_iterations: must be >= 1");
  need(config.cluster_tolerance_m > 0, "objects.cluster_tolerance_m: must be > 0");
  need(config.heightmap_cell_m > 0, "objects.heightmap_cell_m: must be > 0");
  need(config.connect_cell_m > 0, "planes.connect_cell_m: must be > 0");
  need(config.graph.orientation_step_deg > 0 && 360 % config.graph.orientation_step_deg == 0,
       "graph.orientation_step_deg: must divide 360");
  need(config.known_bin.stride >= 1 && config.known_bin.pile_stride >= 1, "known_bin.stride/pile_stride: must be >= 1");
  need(config.known_bin.inner_length_m >= config.known_bin.inner_width_m && config.known_bin.inner_width_m > 0,
       "known_bin.inner_size: length >= width > 0");
  need(config.object_type.empty() || ece::objectTypeFromString(config.object_type).has_value() ||
           config.pile_cardinality > 0,
       "objects.object_type: unknown Table 6.1 type (" + ece::objectTypeNames() +
           ") and no pile_cardinality given (\"\" = unknown)");
  impl_->cfg = std::move(config);
}
Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;
const DetectorConfig& Detector::config() const { return impl_->cfg; }

Detection Detector::detect(const ece::PointCloud& cloud, const DetectOptions& options) const {
  const DetectorConfig& cfg = impl_->cfg;
  if (cfg.gravity == DetectorConfig::Gravity::kScene) return impl_->run(cloud, Eigen::Isometry3d::Identity(), options);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (cloud.frame_id != cfg.world_frame) {
    const auto it = cfg.frames.find(cloud.frame_id);
    if (it == cfg.frames.end()) {
      Detection r;
      r.error = DetectError::kUnknownFrame;
      r.reason = "unknown frame_id '" + cloud.frame_id + "': not the world frame '" + cfg.world_frame +
                 "' and not listed under frames in the perception config";
      r.input_points = cloud.size();
      return r;
    }
    X = it->second;
  }
  return impl_->run(cloud, X, options);
}

Detection Detector::detect(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_W_sensor,
                           const DetectOptions& options) const {
  return impl_->run(cloud, X_W_sensor, options);
}

Detection Detector::Impl::run(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS_in,
                              const DetectOptions& opt) const {
  const auto t0 = Clock::now();
  Detection r;
  r.input_points = cloud.size();
  Eigen::Isometry3d X_WS = X_WS_in;
  std::string up_choice;  // gravity: scene: which plane was taken as horizontal
  if (cloud.points.size() != std::size_t(cloud.width) * cloud.height) {
    r.error = DetectError::kEmptyCloud;
    r.reason = "cloud has " + std::to_string(cloud.points.size()) +
               " points but width * height = " + std::to_string(std::size_t(cloud.width) * cloud.height);
  } else if (cloud.countFinite() == 0) {
    r.error = DetectError::kEmptyCloud;
    r.reason = cloud.points.empty() ? "empty cloud" : "cloud has no finite point";
  } else if (cfg.gravity == DetectorConfig::Gravity::kScene && !estimateUp(cloud, X_WS, r.reason, up_choice)) {
    r.error = DetectError::kNoSupportSurface;
  } else {
    r.X_W_sensor = X_WS;
    if (cfg.known_bin.enabled) {
      knownBin(cloud, X_WS, opt, r);
    } else {
      const Points pts = prepare(cloud, X_WS, cloud.organized() ? cfg.organized_stride : 1, cfg);
      r.used_points = pts.size();
      if (pts.size() < 3) {
        r.error = DetectError::kEmptyCloud;
        r.reason = "no points left after range/crop filtering (" + std::to_string(pts.size()) + ")";
      } else {
        general(pts, X_WS.translation(), opt, r);
      }
    }
  }
  // A failure after a guessed "up" may come from the guess: say what it was.
  if (!up_choice.empty() && r.error == DetectError::kNoSupportSurface) r.reason += " (" + up_choice + ")";
  if (r.graph) {
    // With gravity: scene the "world" is the gravity-aligned frame at the sensor.
    r.graph->frame_id = cfg.world_frame;
    r.graph->stamp_ns = cloud.stamp_ns;
  }
  r.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return r;
}

// Recorded scans carry no extrinsics: "up" is the normal of a large plane, turned towards
// the sensor (the world frame then has its origin at the sensor, z along that normal, yaw
// arbitrary). Of the four largest planes (each >= 5 % of the points): with up_hint, the
// largest within 60 deg of it; without, the largest, where one within 1.5x of its size and
// nearer image up (0 -1 0 in an optical frame) breaks the tie. The choice is described in
// up_choice, so that a failure further on can say which plane was taken as horizontal.
bool Detector::Impl::estimateUp(const ece::PointCloud& cloud, Eigen::Isometry3d& X_WS, std::string& why,
                                std::string& up_choice) const {
  const Points pts = prepare(cloud, Eigen::Isometry3d::Identity(), std::max(cfg.organized_stride, 4), cfg);
  std::vector<int> idx(pts.size());
  std::iota(idx.begin(), idx.end(), 0);
  struct Candidate {
    Eigen::Vector3d n;
    std::size_t inliers;
  };
  std::vector<Candidate> planes;
  for (int k = 0; k < 4 && idx.size() > 100; ++k) {
    auto pl = detail::ransac(pts, idx, PlaneModel::kAny, Eigen::Vector3d::Zero(), 0, cfg, cfg.plane_distance_m * 2);
    if (!pl) break;
    pl->inliers = detail::within(pts, idx, *pl, cfg.plane_distance_m * 2);
    if (pl->inliers.size() < pts.size() / 20) break;
    detail::refit(pts, pl->inliers, *pl);
    Eigen::Vector3d n = pl->n;
    if (pl->d > 0) n = -n;  // towards the sensor at the origin: n . 0 - d > 0 after flip
    planes.push_back({n, pl->inliers.size()});
    std::vector<int> rest;
    std::set_difference(idx.begin(), idx.end(), pl->inliers.begin(), pl->inliers.end(), std::back_inserter(rest));
    idx.swap(rest);
  }
  const Eigen::Vector3d hint = cfg.up_hint.value_or(Eigen::Vector3d(0, -1, 0)).normalized();
  const auto better = [&](const Candidate& c, const Candidate& b) {
    if (cfg.up_hint || c.inliers * 2 > b.inliers * 3 || b.inliers * 2 > c.inliers * 3) return c.inliers > b.inliers;
    return c.n.dot(hint) > b.n.dot(hint);  // within 1.5x of each other: nearer image up
  };
  const Candidate* best = nullptr;
  for (const Candidate& c : planes) {
    if (cfg.up_hint && c.n.dot(hint) <= std::cos(60 * kPi / 180)) continue;
    if (!best || better(c, *best)) best = &c;
  }
  if (!best) {
    why = planes.empty() ? "gravity: scene: no plane with 5 % of the points to take as horizontal"
                         : "gravity: scene: none of the " + std::to_string(planes.size()) +
                               " largest planes lies within 60 deg of up_hint";
    why += "; give the sensor's pose (frames: in the config, ece_detect --camera-pose) or another up_hint";
    return false;
  }
  std::ostringstream os;
  os.precision(2);
  os << std::fixed << "gravity: scene took the plane with sensor-frame normal (" << best->n.x() << ", " << best->n.y()
     << ", " << best->n.z() << "), " << best->inliers << " of " << pts.size()
     << " points, as horizontal; if that is not the floor or table, give the sensor's pose (frames: in the config, "
        "ece_detect --camera-pose) or up_hint";
  up_choice = os.str();
  X_WS = Eigen::Isometry3d(Eigen::Quaterniond::FromTwoVectors(best->n, kUp));
  return true;
}

// General mode (README "Algorithm", steps 2-7): horizontal planes, the support surface among
// them, walls with their corners and edges, then objects and piles. The graph is built
// whenever a support surface was found, also when no object is.
void Detector::Impl::general(const Points& pts, const Eigen::Vector3d& sensor_W, const DetectOptions& opt,
                             Detection& r) const {
  detail::HorizontalPlanes horiz = detail::findHorizontalPlanes(pts, cfg);
  if (horiz.planes.empty()) {
    r.error = DetectError::kNoSupportSurface;
    r.reason = "no support surface: no horizontal plane with at least " + std::to_string(horiz.min_support) + " of " +
               std::to_string(pts.size()) + " points";
    return;
  }
  ece::Result<detail::ChosenSupport> support =
      detail::chooseSupport(pts, std::move(horiz.planes), horiz.off_planes, sensor_W, cfg);
  if (!support) {
    r.error = DetectError::kNoSupportSurface;
    r.reason = support.error();
    return;
  }
  SceneGeometry& g = r.geometry;
  g.support = support->surface;
  // Walls and objects are looked for among the same points above the support.
  const std::vector<int> above = detail::pointsAboveSupport(pts, g.support, cfg);
  g.walls = detail::findWalls(pts, above, *support, sensor_W, cfg);
  detail::addCornersAndEdges(pts, cfg, g);
  detail::Objects objects = detail::findObjects(pts, above, g, cfg, opt);
  g.clusters = std::move(objects.clusters);
  r.graph = buildGraph(g, cfg.graph);
  if (g.clusters.empty()) {
    r.error = DetectError::kNoObject;
    r.reason = "no object: " + std::to_string(objects.points) +
               " points above the support surface, no cluster of at least " + std::to_string(cfg.min_cluster_points);
  }
}

// Sec. 7.2.2 task-tailored detector: the bin's geometry is known, only its pose is measured
// (on every stride-th pixel); the graph is the predefined bin graph (Fig. 6.14): surface,
// four walls, four corners, the pile.
void Detector::Impl::knownBin(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS, const DetectOptions& opt,
                              Detection& r) const {
  const KnownBinConfig& kb = cfg.known_bin;
  const Points pts = prepare(cloud, X_WS, kb.stride, cfg);
  r.used_points = pts.size();
  ece::Result<SupportSurface> floor = detail::measureBinPose(pts, X_WS, cfg);
  if (!floor) {
    r.error = DetectError::kNoBin;
    r.reason = "known bin: " + floor.error();
    return;
  }
  SceneGeometry& g = r.geometry;
  g.support = *floor;
  g.walls = detail::binWalls(g.support, kb);
  deriveCornersAndEdges(g, cfg.corner_max_gap_m, cfg.side_tolerance_m);
  g.edges.clear();  // a bin has none
  // The pile (one, Sec. 6.2.2): every point inside the bin above the floor, on a finer stride.
  const Points fine = prepare(cloud, X_WS, kb.pile_stride, cfg);
  const Points pile_pts = detail::pointsInBin(fine, g.support, cfg);
  r.used_points += fine.size();
  if (pile_pts.size() >= cfg.min_cluster_points) {
    std::vector<int> idx(pile_pts.size());
    std::iota(idx.begin(), idx.end(), 0);
    g.clusters.push_back(detail::makeCluster(pile_pts, idx, g.support, cfg, opt));
  }
  r.graph = buildGraph(g, cfg.graph);
  if (g.clusters.empty()) {
    r.error = DetectError::kNoObject;
    r.reason = "no object: " + std::to_string(pile_pts.size()) + " points inside the bin above its floor";
  }
}

BaselineResult runRansacBaseline(const ece::PointCloud& cloud, int max_planes, double distance_m, int max_iterations) {
  const auto t0 = Clock::now();
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  in->reserve(cloud.size());
  for (const auto& p : cloud.points)
    if (p.allFinite()) {
      pcl::PointXYZ q;
      q.getVector3fMap() = p;
      in->push_back(q);
    }
  BaselineResult r;
  r.points = in->size();
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance_m);
  seg.setMaxIterations(max_iterations);
  seg.setOptimizeCoefficients(true);
  for (int k = 0; k < max_planes && in->size() > 100; ++k) {
    seg.setInputCloud(in);
    pcl::PointIndices idx;
    pcl::ModelCoefficients coef;
    seg.segment(idx, coef);
    if (idx.indices.size() < 100) break;
    ++r.planes;
    std::vector<char> drop(in->size(), 0);
    for (int i : idx.indices) drop[std::size_t(i)] = 1;
    pcl::PointCloud<pcl::PointXYZ>::Ptr next(new pcl::PointCloud<pcl::PointXYZ>);
    next->reserve(in->size() - idx.indices.size());
    for (std::size_t i = 0; i < in->size(); ++i)
      if (!drop[i]) next->push_back((*in)[i]);
    in = next;
  }
  r.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return r;
}

}  // namespace ece::perception
