// Known-bin mode (Sec. 7.2.2, the task-tailored detector): the bin's geometry is known, only
// its pose is measured, from two perpendicular vertical planes (two of its walls).
#include "services/perception/detector_internal.hpp"

#include <iterator>

namespace ece::perception::detail {

ece::Result<SupportSurface> measureBinPose(const Points& pts, const Eigen::Isometry3d& X_WS,
                                           const DetectorConfig& cfg) {
  const KnownBinConfig& kb = cfg.known_bin;
  // Wall band: above the pile's lower part and below the rim.
  std::vector<int> band;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double z = pts[i].z() - kb.floor_height_m;
    if (z > 0.03 && z < kb.wall_height_m - 0.01) band.push_back(int(i));
  }
  const double thr = cfg.plane_distance_m * 1.5;
  auto fail = [](const std::string& why) { return ece::Result<SupportSurface>::fail(why); };
  auto wallA = ransac(pts, band, PlaneModel::kParallelToAxis, kUp, cfg.vertical_tolerance_deg, cfg, thr);
  if (!wallA) return fail("no vertical plane in the wall band (" + std::to_string(band.size()) + " points)");
  wallA->inliers = within(pts, band, *wallA, thr);
  refit(pts, wallA->inliers, *wallA);
  std::vector<int> rest;
  {
    std::vector<int> in = within(pts, band, *wallA, thr);
    std::set_difference(band.begin(), band.end(), in.begin(), in.end(), std::back_inserter(rest));
  }
  const Eigen::Vector3d uA = horizontal(kUp.cross(wallA->n));
  auto wallB = ransac(pts, rest, PlaneModel::kPerpendicularToAxis, uA, cfg.vertical_tolerance_deg, cfg, thr);
  if (!wallB) return fail("no second vertical plane perpendicular to the first");
  wallB->inliers = within(pts, rest, *wallB, thr);
  refit(pts, wallB->inliers, *wallB);
  const std::size_t min_pts = 15;
  if (wallA->inliers.size() < min_pts || wallB->inliers.size() < min_pts)
    return fail("walls too small (" + std::to_string(wallA->inliers.size()) + ", " +
                std::to_string(wallB->inliers.size()) + " points)");
  // Inward: towards where the optical axis meets the floor (the camera looks into the bin).
  const Eigen::Vector3d axis = X_WS.linear().col(2), eye = X_WS.translation();
  if (axis.z() > -0.1) return fail("the camera does not look down into the bin");
  const Eigen::Vector3d look = eye + axis * ((kb.floor_height_m - eye.z()) / axis.z());
  for (Plane* w : {&*wallA, &*wallB}) {
    w->n = horizontal(w->n);
    if (w->n.dot(look) - w->d < 0) {
      w->n = -w->n;
      w->d = -w->d;
    }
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
  const Eigen::Vector3d centre =
      Eigen::Vector3d(c.x(), c.y(), kb.floor_height_m) + nA * ((a_long ? W : L) / 2) + nB * ((a_long ? L : W) / 2);
  const Eigen::Vector3d x_len = a_long ? nB : nA;  // the length runs along the long wall
  SupportSurface floor;
  floor.X_WS.linear().col(0) = horizontal(x_len);
  floor.X_WS.linear().col(1) = kUp.cross(horizontal(x_len));
  floor.X_WS.linear().col(2) = kUp;
  floor.X_WS.translation() = centre;
  floor.size = Eigen::Vector2d(L, W);
  return ece::Result<SupportSurface>::ok(floor);
}

std::vector<WallPlane> binWalls(const SupportSurface& floor, const KnownBinConfig& kb) {
  const double L = kb.inner_length_m, W = kb.inner_width_m;
  const Eigen::Isometry3d& B = floor.X_WS;
  std::vector<WallPlane> walls;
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
    walls.push_back(w);
  }
  return walls;
}

Points pointsInBin(const Points& pts, const SupportSurface& floor, const DetectorConfig& cfg) {
  const KnownBinConfig& kb = cfg.known_bin;
  const double L = kb.inner_length_m, W = kb.inner_width_m;
  const Eigen::Isometry3d B_inv = floor.X_WS.inverse();
  Points pile_pts;
  for (const auto& p : pts) {
    const Eigen::Vector3d q = B_inv * p.cast<double>();
    if (std::abs(q.x()) < L / 2 - cfg.wall_clearance_m && std::abs(q.y()) < W / 2 - cfg.wall_clearance_m &&
        q.z() > cfg.object_min_height_m && q.z() < kb.wall_height_m)
      pile_pts.push_back(p);
  }
  return pile_pts;
}

}  // namespace ece::perception::detail
