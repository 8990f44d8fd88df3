// The only translation unit of ece_perception that includes PCL (segmentation, clustering,
// voxel grid, the RANSAC baseline); pcd_io.cpp holds the PCD reader for the tool.
#include "services/perception/detector.hpp"

#include "common/core/object_catalog.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace ece::perception {

const char* toString(DetectError e) {
  switch (e) {
    case DetectError::None: return "none";
    case DetectError::EmptyCloud: return "empty_cloud";
    case DetectError::UnknownFrame: return "unknown_frame";
    case DetectError::NoSupportSurface: return "no_support_surface";
    case DetectError::NoObject: return "no_object";
    case DetectError::NoBin: return "no_bin";
  }
  return "unknown";
}

namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();
using Points = std::vector<Eigen::Vector3f>;
using Clock = std::chrono::steady_clock;

struct Plane {
  Eigen::Vector3d n = kUp;  // unit
  double d = 0;             // n . p = d
  std::vector<int> inliers;
  double dist(const Eigen::Vector3f& p) const { return n.dot(p.cast<double>()) - d; }
};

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

// PCL RANSAC with an axis constraint on an evenly strided subsample of `idx`.
std::optional<Plane> ransac(const Points& pts, const std::vector<int>& idx, int model, const Eigen::Vector3d& axis,
                            double eps_deg, const DetectorConfig& cfg, double distance) {
  if (idx.size() < 3) return std::nullopt;
  const std::size_t step = std::max<std::size_t>(1, idx.size() / std::size_t(std::max(3, cfg.ransac_points)));
  pcl::PointCloud<pcl::PointXYZ>::Ptr sub(new pcl::PointCloud<pcl::PointXYZ>);
  sub->reserve(idx.size() / step + 1);
  for (std::size_t i = 0; i < idx.size(); i += step) {
    pcl::PointXYZ p;
    p.getVector3fMap() = pts[std::size_t(idx[i])];
    sub->push_back(p);
  }
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(model);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(cfg.ransac_iterations);
  seg.setAxis(axis.cast<float>());
  seg.setEpsAngle(eps_deg * kPi / 180.0);
  seg.setOptimizeCoefficients(false);  // refit below on all inliers instead
  seg.setInputCloud(sub);
  pcl::PointIndices in;
  pcl::ModelCoefficients coef;
  seg.segment(in, coef);
  if (in.indices.size() < 3 || coef.values.size() != 4) return std::nullopt;
  Plane pl;
  pl.n = Eigen::Vector3d(coef.values[0], coef.values[1], coef.values[2]);
  const double norm = pl.n.norm();
  if (!(norm > 0)) return std::nullopt;
  pl.n /= norm;
  pl.d = -coef.values[3] / norm;
  return pl;
}

// Least-squares plane through the given points (smallest eigenvector of the covariance).
bool refit(const Points& pts, const std::vector<int>& idx, Plane& pl) {
  if (idx.size() < 3) return false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : idx) c += pts[std::size_t(i)].cast<double>();
  c /= double(idx.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int i : idx) {
    const Eigen::Vector3d q = pts[std::size_t(i)].cast<double>() - c;
    C += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Eigen::Vector3d n = es.eigenvectors().col(0);
  if (n.dot(pl.n) < 0) n = -n;
  pl.n = n;
  pl.d = n.dot(c);
  return true;
}

std::vector<int> within(const Points& pts, const std::vector<int>& idx, const Plane& pl, double distance) {
  std::vector<int> out;
  for (int i : idx)
    if (std::abs(pl.dist(pts[std::size_t(i)])) <= distance) out.push_back(i);
  return out;
}

// Largest 8-connected component of points rasterised on a dense 2D grid (coords a, b).
std::vector<int> largestComponent(const Points& pts, const std::vector<int>& idx, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, double cell) {
  if (idx.empty()) return {};
  const Eigen::Vector3f af = a.cast<float>(), bf = b.cast<float>();
  std::vector<float> ca(idx.size()), cb(idx.size());
  float a0 = 1e30f, a1 = -1e30f, b0 = 1e30f, b1 = -1e30f;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Vector3f& p = pts[std::size_t(idx[k])];
    ca[k] = p.dot(af);
    cb[k] = p.dot(bf);
    a0 = std::min(a0, ca[k]); a1 = std::max(a1, ca[k]);
    b0 = std::min(b0, cb[k]); b1 = std::max(b1, cb[k]);
  }
  // Bound the grid (a 100 m scan at 2 cm would be 25 M cells): coarsen the cell instead.
  double c = cell;
  while ((double(a1 - a0) / c + 1) * (double(b1 - b0) / c + 1) > 4e6) c *= 2;
  const int na = int((a1 - a0) / c) + 1, nb = int((b1 - b0) / c) + 1;
  std::vector<int> cell_of(idx.size());
  std::vector<int> count(std::size_t(na) * std::size_t(nb), 0);
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const int ia = std::min(na - 1, int((ca[k] - a0) / c)), ib = std::min(nb - 1, int((cb[k] - b0) / c));
    cell_of[k] = ia * nb + ib;
    ++count[std::size_t(cell_of[k])];
  }
  std::vector<int> label(count.size(), -1);
  std::vector<std::size_t> sizes;
  std::vector<int> stack;
  for (std::size_t k0 = 0; k0 < idx.size(); ++k0) {
    const int start = cell_of[k0];
    if (label[std::size_t(start)] >= 0) continue;
    const int id = int(sizes.size());
    sizes.push_back(0);
    label[std::size_t(start)] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int q = stack.back();
      stack.pop_back();
      sizes.back() += std::size_t(count[std::size_t(q)]);
      const int qa = q / nb, qb = q % nb;
      for (int da = -1; da <= 1; ++da)
        for (int db = -1; db <= 1; ++db) {
          const int ra = qa + da, rb = qb + db;
          if (ra < 0 || rb < 0 || ra >= na || rb >= nb) continue;
          const std::size_t r = std::size_t(ra * nb + rb);
          if (count[r] > 0 && label[r] < 0) {
            label[r] = id;
            stack.push_back(int(r));
          }
        }
    }
  }
  const int best = int(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  std::vector<int> out;
  out.reserve(sizes[std::size_t(best)]);
  for (std::size_t k = 0; k < idx.size(); ++k)
    if (label[std::size_t(cell_of[k])] == best) out.push_back(idx[k]);
  return out;  // idx order is kept (sorted when idx is)
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

Eigen::Vector3d horizontal(const Eigen::Vector3d& v) { return Eigen::Vector3d(v.x(), v.y(), 0).normalized(); }

// Signed distance of a point's xy outside the support rectangle (<= 0 inside).
struct RectTest {
  Eigen::Matrix3d R_SW;
  Eigen::Vector3d p_SW;
  double hx, hy;
  explicit RectTest(const SupportSurface& s)
      : R_SW(s.X_WS.linear().transpose()), p_SW(-R_SW * s.X_WS.translation()), hx(s.size.x() / 2), hy(s.size.y() / 2) {}
  double operator()(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p = R_SW * p_W + p_SW;
    const double dx = std::abs(p.x()) - hx, dy = std::abs(p.y()) - hy;
    if (dx <= 0 && dy <= 0) return std::max(dx, dy);
    return std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  }
};

SupportSurface supportFrom(const Points& pts, const Plane& pl) {
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(pl.inliers.size());
  for (int i : pl.inliers) xy.push_back(pts[std::size_t(i)].head<2>().cast<double>());
  const Rect2d r = minAreaRect(xy);
  SupportSurface s;
  const Eigen::Vector3d z = pl.n;
  Eigen::Vector3d x(r.axis_x.x(), r.axis_x.y(), 0);
  x = (x - z * z.dot(x)).normalized();
  s.X_WS.linear().col(0) = x;
  s.X_WS.linear().col(1) = z.cross(x);
  s.X_WS.linear().col(2) = z;
  // Centre: on the plane above the rectangle centre.
  const double cz = (pl.d - z.x() * r.centre.x() - z.y() * r.centre.y()) / z.z();
  s.X_WS.translation() = Eigen::Vector3d(r.centre.x(), r.centre.y(), cz);
  s.size = r.size;
  s.inliers = pl.inliers.size();
  return s;
}

// Height of p above the support plane.
double heightAbove(const SupportSurface& s, const Eigen::Vector3f& p) {
  return s.normal().dot(p.cast<double>() - s.X_WS.translation());
}

ObjectCluster makeCluster(const Points& pts, const std::vector<int>& idx, const SupportSurface& s, const DetectorConfig& cfg,
                          const DetectOptions& opt) {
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
    const std::int64_t key = (std::int64_t(std::floor(xy[k].x() / cell)) << 32) ^ (std::int64_t(std::floor(xy[k].y() / cell)) & 0xffffffff);
    double& v = cells[key];
    v = std::max(v, std::min(h[k], top));
  }
  for (const auto& [k, v] : cells) c.volume_m3 += v * cell * cell;
  c.object_type = opt.object_type.value_or(cfg.object_type);
  const auto type = ece::objectTypeFromString(c.object_type);
  if (opt.pile_cardinality) {
    c.cardinality = *opt.pile_cardinality;
  } else if (cfg.pile_cardinality > 0) {
    c.cardinality = cfg.pile_cardinality;
  } else if (type) {
    // Height-map volume of one resting object: a spheroid shows its upper half over a
    // cylinder of its lower half's height, (5/3) pi a^2 c; a cylinder or cube its full volume.
    const ece::ObjectSpec& spec = ece::objectSpec(*type);
    const double one = spec.shape == ece::ObjectShape::kSpheroid ? 5.0 / 3.0 * kPi * spec.radius_m * spec.radius_m * spec.half_height_m
                                                                 : spec.volume_m3();
    c.cardinality = std::max(1, int(std::lround(c.volume_m3 / one)));
  }
  return c;
}

std::vector<std::vector<int>> euclideanClusters(const Points& pts, const std::vector<int>& idx, const DetectorConfig& cfg) {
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

struct Detector::Impl {
  DetectorConfig cfg;

  Detection run(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS_in, const DetectOptions& opt) const;
  bool estimateUp(const ece::PointCloud& cloud, Eigen::Isometry3d& X_WS, std::string& why) const;
  void general(const Points& pts, const Eigen::Vector3d& sensor_W, const DetectOptions& opt, Detection& r) const;
  void knownBin(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS, const DetectOptions& opt, Detection& r) const;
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
  need(ece::objectTypeFromString(config.object_type).has_value() || config.pile_cardinality > 0,
       "objects.object_type: unknown Table 6.1 type (" + ece::objectTypeNames() + ") and no pile_cardinality given");
  impl_->cfg = std::move(config);
}
Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;
const DetectorConfig& Detector::config() const { return impl_->cfg; }

Detection Detector::detect(const ece::PointCloud& cloud, const DetectOptions& options) const {
  const DetectorConfig& cfg = impl_->cfg;
  if (cfg.gravity == DetectorConfig::Gravity::Scene) return impl_->run(cloud, Eigen::Isometry3d::Identity(), options);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (cloud.frame_id != cfg.world_frame) {
    const auto it = cfg.frames.find(cloud.frame_id);
    if (it == cfg.frames.end()) {
      Detection r;
      r.error = DetectError::UnknownFrame;
      r.reason = "unknown frame_id '" + cloud.frame_id + "': not the world frame '" + cfg.world_frame +
                 "' and not listed under frames in the perception config";
      r.input_points = cloud.size();
      return r;
    }
    X = it->second;
  }
  return impl_->run(cloud, X, options);
}

Detection Detector::detect(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_W_sensor, const DetectOptions& options) const {
  return impl_->run(cloud, X_W_sensor, options);
}

Detection Detector::Impl::run(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS_in, const DetectOptions& opt) const {
  const auto t0 = Clock::now();
  Detection r;
  r.input_points = cloud.size();
  Eigen::Isometry3d X_WS = X_WS_in;
  if (cloud.points.size() != std::size_t(cloud.width) * cloud.height) {
    r.error = DetectError::EmptyCloud;
    r.reason = "cloud has " + std::to_string(cloud.points.size()) + " points but width * height = " +
               std::to_string(std::size_t(cloud.width) * cloud.height);
  } else if (cloud.countFinite() == 0) {
    r.error = DetectError::EmptyCloud;
    r.reason = cloud.points.empty() ? "empty cloud" : "cloud has no finite point";
  } else if (cfg.gravity == DetectorConfig::Gravity::Scene && !estimateUp(cloud, X_WS, r.reason)) {
    r.error = DetectError::NoSupportSurface;
  } else {
    r.X_W_sensor = X_WS;
    if (cfg.known_bin.enabled) {
      knownBin(cloud, X_WS, opt, r);
    } else {
      const Points pts = prepare(cloud, X_WS, cloud.organized() ? cfg.organized_stride : 1, cfg);
      r.used_points = pts.size();
      if (pts.size() < 3) {
        r.error = DetectError::EmptyCloud;
        r.reason = "no points left after range/crop filtering (" + std::to_string(pts.size()) + ")";
      } else {
        general(pts, X_WS.translation(), opt, r);
      }
    }
  }
  if (r.graph) {
    // With gravity: scene the "world" is the gravity-aligned frame at the sensor.
    r.graph->frame_id = cfg.world_frame;
    r.graph->stamp_ns = cloud.stamp_ns;
  }
  r.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return r;
}

// Recorded scans carry no extrinsics: take as "up" the normal of the largest plane within
// 60 deg of the sensor-frame hint, oriented towards the sensor. The world frame then has
// its origin at the sensor and z along that normal (yaw arbitrary).
bool Detector::Impl::estimateUp(const ece::PointCloud& cloud, Eigen::Isometry3d& X_WS, std::string& why) const {
  const Points pts = prepare(cloud, Eigen::Isometry3d::Identity(), std::max(cfg.organized_stride, 4), cfg);
  std::vector<int> idx(pts.size());
  std::iota(idx.begin(), idx.end(), 0);
  const Eigen::Vector3d hint = cfg.up_hint.normalized();
  for (int k = 0; k < 4 && idx.size() > 100; ++k) {
    auto pl = ransac(pts, idx, pcl::SACMODEL_PLANE, Eigen::Vector3d::Zero(), 0, cfg, cfg.plane_distance_m * 2);
    if (!pl) break;
    pl->inliers = within(pts, idx, *pl, cfg.plane_distance_m * 2);
    if (pl->inliers.size() < pts.size() / 20) break;
    refit(pts, pl->inliers, *pl);
    Eigen::Vector3d n = pl->n;
    if (pl->d > 0) n = -n;  // towards the sensor at the origin: n . 0 - d > 0 after flip
    if (n.dot(hint) > std::cos(60 * kPi / 180)) {
      X_WS = Eigen::Isometry3d(Eigen::Quaterniond::FromTwoVectors(n, kUp));
      return true;
    }
    std::vector<int> rest;
    std::set_difference(idx.begin(), idx.end(), pl->inliers.begin(), pl->inliers.end(), std::back_inserter(rest));
    idx.swap(rest);
  }
  why = "gravity: scene: no large plane within 60 deg of up_hint";
  return false;
}

void Detector::Impl::general(const Points& pts, const Eigen::Vector3d& sensor_W, const DetectOptions& opt, Detection& r) const {
  const double thr = cfg.plane_distance_m;
  std::vector<int> all(pts.size());
  std::iota(all.begin(), all.end(), 0);

  // 1. Horizontal planes (gravity known: normal within horizontal_tolerance of up).
  std::vector<Plane> horiz;
  std::vector<int> rest = all;
  const std::size_t min_support = std::max<std::size_t>(30, std::size_t(cfg.min_support_fraction * double(pts.size())));
  for (int k = 0; k < cfg.max_horizontal_planes && rest.size() >= min_support; ++k) {
    auto pl = ransac(pts, rest, pcl::SACMODEL_PERPENDICULAR_PLANE, kUp, cfg.horizontal_tolerance_deg, cfg, thr);
    if (!pl) break;
    if (pl->n.z() < 0) { pl->n = -pl->n; pl->d = -pl->d; }
    std::vector<int> in = within(pts, rest, *pl, thr);
    if (in.size() < min_support) break;  // the best remaining plane is too small: none left
    const Eigen::Vector3d a = horizontal(pl->n.cross(Eigen::Vector3d::UnitX()).norm() > 0.1 ? pl->n.cross(Eigen::Vector3d::UnitX()) : pl->n.cross(Eigen::Vector3d::UnitY()));
    const Eigen::Vector3d b = pl->n.cross(a).normalized();
    std::vector<int> comp = largestComponent(pts, in, a, b, cfg.connect_cell_m);
    // Refine twice with a shrinking band so that neighbouring surfaces (a bin rim, the
    // ground 1 cm below a bin floor) do not pull the fit.
    refit(pts, comp, *pl);
    comp = within(pts, comp, *pl, thr / 2);
    // Again on a finer grid: stray points of a surface just below (the ground seen 3 cm past
    // a bin wall) must not stretch the rectangle.
    comp = largestComponent(pts, comp, a, b, cfg.connect_cell_m / 2);
    refit(pts, comp, *pl);
    // Only points near the refitted plane leave the pool: a slightly tilted RANSAC hypothesis
    // can graze a bin floor 1 cm above the ground, which must stay for the next round. A far,
    // noisy floor may come back as a second plane a few mm lower; the support rule below
    // ignores such planes (nothing rests on them) and max_horizontal_planes leaves room.
    const std::vector<int> band = within(pts, rest, *pl, thr);
    std::vector<int> left;
    std::set_difference(rest.begin(), rest.end(), band.begin(), band.end(), std::back_inserter(left));
    rest.swap(left);
    if (comp.size() < min_support) continue;
    if (pl->n.z() < std::cos(cfg.horizontal_tolerance_deg * kPi / 180)) continue;
    pl->inliers = std::move(comp);
    horiz.push_back(std::move(*pl));
  }
  if (horiz.empty()) {
    r.error = DetectError::NoSupportSurface;
    r.reason = "no support surface: no horizontal plane with at least " + std::to_string(min_support) + " of " +
               std::to_string(pts.size()) + " points";
    return;
  }
  // 2. The support surface: objects rest on the highest plane that has object-like points
  // above its interior (a bin floor, not the ground around the bin; a table, not the floor
  // below it; never a bin rim). The interior excludes a 1.5 cm border so that the walls rising
  // at a floor's boundary do not count as objects.
  // A support surface lies below the sensor (a ceiling is horizontal too).
  horiz.erase(std::remove_if(horiz.begin(), horiz.end(),
                             [&](const Plane& pl) { return pl.n.dot(sensor_W) - pl.d < 0.05; }),
              horiz.end());
  if (horiz.empty()) {
    r.error = DetectError::NoSupportSurface;
    r.reason = "no support surface: every horizontal plane lies above the sensor";
    return;
  }
  std::vector<SupportSurface> cand;
  std::size_t best = horiz.size();
  for (std::size_t k = 0; k < horiz.size(); ++k) {
    cand.push_back(supportFrom(pts, horiz[k]));
    std::size_t above = 0;
    const RectTest inside(cand[k]);
    for (int i : rest) {  // points not on any horizontal plane
      const auto& p = pts[std::size_t(i)];
      const double h = heightAbove(cand[k], p);
      if (h > cfg.object_min_height_m && h < cfg.max_object_height_m && inside(p.cast<double>()) < -0.015) ++above;
    }
    if (above >= std::max<std::size_t>(10, cfg.min_cluster_points / 2) && (best == horiz.size() || cand[k].height() > cand[best].height())) best = k;
  }
  if (best == horiz.size()) best = 0;
  // A filled plane higher than the choice and standing inside it is a platform on it (an
  // empty bin's floor on the ground, an empty table over the floor): the walls of the bin
  // counted as "objects" on the ground. Rims and ledges are rings or strips, not filled.
  auto filled = [&](std::size_t k) {
    std::unordered_map<std::int64_t, char> cells;
    const double c = cfg.connect_cell_m;
    for (int i : horiz[k].inliers)
      cells[(std::int64_t(std::floor(pts[std::size_t(i)].x() / c)) << 32) ^ (std::int64_t(std::floor(pts[std::size_t(i)].y() / c)) & 0xffffffff)] = 1;
    return double(cells.size()) * c * c / std::max(1e-9, cand[k].size.prod());
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < horiz.size(); ++k) {
      if (k == best || cand[k].height() <= cand[best].height() + 0.005) continue;
      if (RectTest(cand[best])(cand[k].X_WS.translation()) > 0 || filled(k) < 0.4) continue;
      best = k;
      changed = true;
    }
  }
  SceneGeometry& g = r.geometry;
  g.support = cand[best];
  const SupportSurface& S = g.support;
  const double zs = S.height();

  // 3. Walls: vertical planes among the points above the support surface near its extent.
  std::vector<int> up_pts;
  const RectTest inS(S);
  for (int i : all) {
    const double h = heightAbove(S, pts[std::size_t(i)]);
    if (h > 2 * thr && h < 2.5 && inS(pts[std::size_t(i)].cast<double>()) < 0.15) up_pts.push_back(i);
  }
  rest = up_pts;
  for (int k = 0; k < cfg.max_walls && rest.size() >= cfg.min_wall_points; ++k) {
    auto pl = ransac(pts, rest, pcl::SACMODEL_PARALLEL_PLANE, kUp, cfg.vertical_tolerance_deg, cfg, thr);
    if (!pl) break;
    std::vector<int> in = within(pts, rest, *pl, thr);
    std::vector<int> left;
    std::set_difference(rest.begin(), rest.end(), in.begin(), in.end(), std::back_inserter(left));
    rest.swap(left);
    const Eigen::Vector3d along = horizontal(kUp.cross(pl->n));
    std::vector<int> comp = largestComponent(pts, in, along, kUp, cfg.connect_cell_m);
    if (comp.size() < cfg.min_wall_points) {
      if (in.size() < cfg.min_wall_points) break;
      continue;
    }
    refit(pts, comp, *pl);
    comp = within(pts, comp, *pl, thr / 2);
    {
      // A bin's rim is a strip 0..t behind the inner face at the wall's top: half of it falls
      // in the band and pulls the face outwards. Fit the face on what lies below the top 1.5 cm.
      std::vector<double> hs;
      for (int i : comp) hs.push_back(heightAbove(S, pts[std::size_t(i)]));
      const double top = percentile(hs, 0.99);
      std::vector<int> face;
      for (std::size_t k2 = 0; k2 < comp.size(); ++k2)
        if (hs[k2] < top - 0.015) face.push_back(comp[k2]);
      refit(pts, face.size() >= cfg.min_wall_points / 2 ? face : comp, *pl);
    }
    if (std::abs(pl->n.z()) > std::sin(cfg.vertical_tolerance_deg * kPi / 180)) continue;
    // Into free space = towards the sensor, which sees this face: a bin's inner walls, the
    // front of a wall behind a table, the outer faces of a box standing on it (Fig. 6.9).
    if (pl->n.dot(sensor_W) - pl->d < 0) { pl->n = -pl->n; pl->d = -pl->d; }
    const Eigen::Vector3d n = pl->n;
    const Eigen::Vector3d u = horizontal(kUp.cross(n));
    // The wall line at support height closest to the support centre; u range of the inliers.
    Eigen::Vector3d o = S.X_WS.translation() - n * (n.dot(S.X_WS.translation()) - pl->d);
    std::vector<double> us, hs;
    for (int i : comp) {
      us.push_back(u.dot(pts[std::size_t(i)].cast<double>() - o));
      hs.push_back(heightAbove(S, pts[std::size_t(i)]));
    }
    const double u0 = percentile(us, 0.005), u1 = percentile(us, 0.995);
    const double h0 = percentile(hs, 0.01), h1 = percentile(hs, 0.99);
    WallPlane w;
    w.inward_normal = n;
    w.offset = pl->d;
    w.p0 = o + u * u0;
    w.p1 = o + u * u1;
    w.p0.z() = w.p1.z() = zs;
    w.top_z = zs + h1;
    w.inliers = comp.size();
    if (h1 < cfg.min_wall_height_m || h0 > cfg.max_wall_gap_m || w.length() < cfg.min_wall_length_m) continue;
    // Adjacent to the support surface: the foot comes within max_wall_gap of the rectangle.
    double gap = 1e9;
    for (int s = 0; s <= 20; ++s) gap = std::min(gap, inS(w.p0 + (w.p1 - w.p0) * (s / 20.0)));
    if (gap > cfg.max_wall_gap_m) continue;
    g.walls.push_back(w);
  }
  deriveCornersAndEdges(g, cfg.corner_max_gap_m, cfg.side_tolerance_m);
  // A convex edge needs evidence of the drop: points beyond it well below the surface.
  // Without it, the side is where the view or the crop box ends.
  std::vector<ConvexEdge> edges;
  for (const ConvexEdge& e : g.edges) {
    const Eigen::Vector3d along = (e.p1 - e.p0).normalized();
    const double len = (e.p1 - e.p0).norm();
    std::size_t n = 0;
    for (const auto& p : pts) {
      const Eigen::Vector3d q = p.cast<double>() - e.p0;
      const double out = q.dot(e.outward), s = q.dot(along);
      if (out > 0.01 && out < 0.8 && s > 0 && s < len && heightAbove(S, p) < -cfg.edge_drop_m && ++n >= cfg.edge_min_points) break;
    }
    if (n >= cfg.edge_min_points) edges.push_back(e);
  }
  g.edges = std::move(edges);

  // 4. Objects: what is left above the support surface, inside it, clear of the walls.
  std::vector<int> obj;
  for (int i : up_pts) {
    const Eigen::Vector3f& p = pts[std::size_t(i)];
    const double h = heightAbove(S, p);
    if (h < cfg.object_min_height_m || h > cfg.max_object_height_m) continue;
    if (inS(p.cast<double>()) > -0.002) continue;
    bool near_wall = false;
    for (const WallPlane& w : g.walls)
      if (w.inward_normal.dot(p.cast<double>()) - w.offset < cfg.wall_clearance_m) near_wall = true;
    if (!near_wall) obj.push_back(i);
  }
  for (const auto& c : euclideanClusters(pts, obj, cfg)) g.clusters.push_back(makeCluster(pts, c, S, cfg, opt));
  sortClusters(g.clusters);
  r.graph = buildGraph(g, cfg.graph);
  if (g.clusters.empty()) {
    r.error = DetectError::NoObject;
    r.reason = "no object: " + std::to_string(obj.size()) + " points above the support surface, no cluster of at least " +
               std::to_string(cfg.min_cluster_points);
  }
}

// Sec. 7.2.2 task-tailored detector: the bin's geometry is known, only its pose is measured
// from two perpendicular vertical planes (two of its walls); the graph is the predefined
// bin graph (Fig. 6.14): surface, four walls, four corners, the pile.
void Detector::Impl::knownBin(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_WS, const DetectOptions& opt, Detection& r) const {
  const KnownBinConfig& kb = cfg.known_bin;
  const Points pts = prepare(cloud, X_WS, kb.stride, cfg);
  r.used_points = pts.size();
  // Wall band: above the pile's lower part and below the rim.
  std::vector<int> band;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double z = pts[i].z() - kb.floor_height_m;
    if (z > 0.03 && z < kb.wall_height_m - 0.01) band.push_back(int(i));
  }
  const double thr = cfg.plane_distance_m * 1.5;
  auto fail = [&](const std::string& why) {
    r.error = DetectError::NoBin;
    r.reason = "known bin: " + why;
  };
  auto wallA = ransac(pts, band, pcl::SACMODEL_PARALLEL_PLANE, kUp, cfg.vertical_tolerance_deg, cfg, thr);
  if (!wallA) return fail("no vertical plane in the wall band (" + std::to_string(band.size()) + " points)");
  wallA->inliers = within(pts, band, *wallA, thr);
  refit(pts, wallA->inliers, *wallA);
  std::vector<int> rest;
  {
    std::vector<int> in = within(pts, band, *wallA, thr);
    std::set_difference(band.begin(), band.end(), in.begin(), in.end(), std::back_inserter(rest));
  }
  const Eigen::Vector3d uA = horizontal(kUp.cross(wallA->n));
  auto wallB = ransac(pts, rest, pcl::SACMODEL_PERPENDICULAR_PLANE, uA, cfg.vertical_tolerance_deg, cfg, thr);
  if (!wallB) return fail("no second vertical plane perpendicular to the first");
  wallB->inliers = within(pts, rest, *wallB, thr);
  refit(pts, wallB->inliers, *wallB);
  const std::size_t min_pts = 15;
  if (wallA->inliers.size() < min_pts || wallB->inliers.size() < min_pts)
    return fail("walls too small (" + std::to_string(wallA->inliers.size()) + ", " + std::to_string(wallB->inliers.size()) + " points)");
  // Inward: towards where the optical axis meets the floor (the camera looks into the bin).
  const Eigen::Vector3d axis = X_WS.linear().col(2), eye = X_WS.translation();
  if (axis.z() > -0.1) return fail("the camera does not look down into the bin");
  const Eigen::Vector3d look = eye + axis * ((kb.floor_height_m - eye.z()) / axis.z());
  for (Plane* w : {&*wallA, &*wallB}) {
    w->n = horizontal(w->n);
    if (w->n.dot(look) - w->d < 0) { w->n = -w->n; w->d = -w->d; }
  }
  auto extent = [&](const Plane& w) {
    const Eigen::Vector3d u = horizontal(kUp.cross(w.n));
    std::vector<double> s;
    for (int i : w.inliers) s.push_back(u.dot(pts[std::size_t(i)].cast<double>()));
    return percentile(s, 0.99) - percentile(s, 0.01);
  };
  const bool a_long = extent(*wallA) >= extent(*wallB);
  Eigen::Matrix2d M;
  M << wallA->n.head<2>().transpose(), wallB->n.head<2>().transpose();
  if (std::abs(M.determinant()) < 0.5) return fail("the two walls are not perpendicular");
  const Eigen::Vector2d c = M.inverse() * Eigen::Vector2d(wallA->d, wallB->d);
  const double L = kb.inner_length_m, W = kb.inner_width_m;
  const Eigen::Vector3d nA = wallA->n, nB = wallB->n;
  const Eigen::Vector3d centre = Eigen::Vector3d(c.x(), c.y(), kb.floor_height_m) + nA * ((a_long ? W : L) / 2) + nB * ((a_long ? L : W) / 2);
  const Eigen::Vector3d x_len = a_long ? nB : nA;  // the length runs along the long wall
  SceneGeometry& g = r.geometry;
  g.support.X_WS.linear().col(0) = horizontal(x_len);
  g.support.X_WS.linear().col(1) = kUp.cross(horizontal(x_len));
  g.support.X_WS.linear().col(2) = kUp;
  g.support.X_WS.translation() = centre;
  g.support.size = Eigen::Vector2d(L, W);
  const Eigen::Isometry3d& B = g.support.X_WS;
  const Eigen::Vector3d mids[4] = {{L / 2, 0, 0}, {-L / 2, 0, 0}, {0, W / 2, 0}, {0, -W / 2, 0}};
  const Eigen::Vector3d ins[4] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}};
  for (int k = 0; k < 4; ++k) {
    WallPlane w;
    w.inward_normal = B.linear() * ins[k];
    const Eigen::Vector3d m = B * mids[k];
    w.offset = w.inward_normal.dot(m);
    const Eigen::Vector3d along = B.linear() * (k < 2 ? Eigen::Vector3d(0, W / 2, 0) : Eigen::Vector3d(L / 2, 0, 0));
    w.p0 = m - along;
    w.p1 = m + along;
    w.top_z = kb.floor_height_m + kb.wall_height_m;
    g.walls.push_back(w);
  }
  deriveCornersAndEdges(g, cfg.corner_max_gap_m, cfg.side_tolerance_m);
  g.edges.clear();  // a bin has none
  // The pile (one, Sec. 6.2.2): every point inside the bin above the floor, clear of the walls.
  const Points fine = prepare(cloud, X_WS, kb.pile_stride, cfg);
  const Eigen::Isometry3d B_inv = B.inverse();
  Points pile_pts;
  for (const auto& p : fine) {
    const Eigen::Vector3d q = B_inv * p.cast<double>();
    if (std::abs(q.x()) < L / 2 - cfg.wall_clearance_m && std::abs(q.y()) < W / 2 - cfg.wall_clearance_m &&
        q.z() > cfg.object_min_height_m && q.z() < kb.wall_height_m)
      pile_pts.push_back(p);
  }
  r.used_points += fine.size();
  if (pile_pts.size() >= cfg.min_cluster_points) {
    std::vector<int> idx(pile_pts.size());
    std::iota(idx.begin(), idx.end(), 0);
    g.clusters.push_back(makeCluster(pile_pts, idx, g.support, cfg, opt));
  }
  r.graph = buildGraph(g, cfg.graph);
  if (g.clusters.empty()) {
    r.error = DetectError::NoObject;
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
