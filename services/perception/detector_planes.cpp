// Plane fitting (and percentile) shared by the phases, and phase 1 of the general mode: the
// horizontal planes (README "Algorithm", step 2). One of the PCL translation units (RANSAC).
#include "services/perception/detector_internal.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>

#include <iterator>
#include <numeric>

namespace ece::perception::detail {

namespace {

int pclModel(PlaneModel m) {
  switch (m) {
    case PlaneModel::kAny: return pcl::SACMODEL_PLANE;
    case PlaneModel::kPerpendicularToAxis: return pcl::SACMODEL_PERPENDICULAR_PLANE;
    case PlaneModel::kParallelToAxis: return pcl::SACMODEL_PARALLEL_PLANE;
  }
  return pcl::SACMODEL_PLANE;
}

}  // namespace

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

// PCL RANSAC with an axis constraint on an evenly strided subsample of `idx`.
std::optional<Plane> ransac(const Points& pts, const std::vector<int>& idx, PlaneModel model,
                            const Eigen::Vector3d& axis, double eps_deg, const DetectorConfig& cfg, double distance) {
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
  seg.setModelType(pclModel(model));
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
    a0 = std::min(a0, ca[k]);
    a1 = std::max(a1, ca[k]);
    b0 = std::min(b0, cb[k]);
    b1 = std::max(b1, cb[k]);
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

// Gravity is known, so horizontal planes are fitted with an axis constraint (normal within
// horizontal_tolerance of up) and need no normals.
HorizontalPlanes findHorizontalPlanes(const Points& pts, const DetectorConfig& cfg) {
  const double thr = cfg.plane_distance_m;
  HorizontalPlanes out;
  std::vector<int>& rest = out.off_planes;
  rest.resize(pts.size());
  std::iota(rest.begin(), rest.end(), 0);
  const std::size_t min_support = std::max<std::size_t>(30, std::size_t(cfg.min_support_fraction * double(pts.size())));
  for (int k = 0; k < cfg.max_horizontal_planes && rest.size() >= min_support; ++k) {
    auto pl = ransac(pts, rest, PlaneModel::kPerpendicularToAxis, kUp, cfg.horizontal_tolerance_deg, cfg, thr);
    if (!pl) break;
    if (pl->n.z() < 0) {
      pl->n = -pl->n;
      pl->d = -pl->d;
    }
    std::vector<int> in = within(pts, rest, *pl, thr);
    if (in.size() < min_support) break;  // the best remaining plane is too small: none left
    const Eigen::Vector3d a =
        horizontal(pl->n.cross(Eigen::Vector3d::UnitX()).norm() > 0.1 ? pl->n.cross(Eigen::Vector3d::UnitX())
                                                                      : pl->n.cross(Eigen::Vector3d::UnitY()));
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
    // noisy floor may come back as a second plane a few mm lower; the support rule
    // (chooseSupport) ignores such planes (nothing rests on them) and max_horizontal_planes
    // leaves room.
    const std::vector<int> band = within(pts, rest, *pl, thr);
    std::vector<int> left;
    std::set_difference(rest.begin(), rest.end(), band.begin(), band.end(), std::back_inserter(left));
    rest.swap(left);
    if (comp.size() < min_support) continue;
    if (pl->n.z() < std::cos(cfg.horizontal_tolerance_deg * kPi / 180)) continue;
    pl->inliers = std::move(comp);
    out.planes.push_back(std::move(*pl));
  }
  out.min_support = min_support;
  return out;
}

}  // namespace ece::perception::detail
