// Phase 2 of the general mode: which horizontal plane is the support surface (README
// "Algorithm", step 3), and the points above it that the later phases look at.
#include "services/perception/detector_internal.hpp"

#include "services/perception/geometry.hpp"

#include <unordered_map>

namespace ece::perception::detail {

namespace {

// Frame X_WS: z = the fitted normal, x = the long side of the inliers' minimum-area rectangle.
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

}  // namespace

// Objects rest on the highest plane that has object-like points above its interior (a bin
// floor, not the ground around the bin; a table, not the floor below it; never a bin rim).
// The interior excludes a 1.5 cm border so that the walls rising at a floor's boundary do
// not count as objects.
ece::Result<SupportSurface> chooseSupport(const Points& pts, std::vector<Plane> horiz,
                                          const std::vector<int>& off_planes, const Eigen::Vector3d& sensor_W,
                                          const DetectorConfig& cfg) {
  // A support surface lies below the sensor (a ceiling is horizontal too).
  horiz.erase(
      std::remove_if(horiz.begin(), horiz.end(), [&](const Plane& pl) { return pl.n.dot(sensor_W) - pl.d < 0.05; }),
      horiz.end());
  if (horiz.empty())
    return ece::Result<SupportSurface>::fail("no support surface: every horizontal plane lies above the sensor");
  std::vector<SupportSurface> cand;
  std::size_t best = horiz.size();
  for (std::size_t k = 0; k < horiz.size(); ++k) {
    cand.push_back(supportFrom(pts, horiz[k]));
    std::size_t above = 0;
    const RectTest inside(cand[k]);
    for (int i : off_planes) {  // points not on any horizontal plane
      const auto& p = pts[std::size_t(i)];
      const double h = heightAbove(cand[k], p);
      if (h > cfg.object_min_height_m && h < cfg.max_object_height_m && inside(p.cast<double>()) < -0.015) ++above;
    }
    if (above >= std::max<std::size_t>(10, cfg.min_cluster_points / 2) &&
        (best == horiz.size() || cand[k].height() > cand[best].height()))
      best = k;
  }
  if (best == horiz.size()) best = 0;
  // A filled plane higher than the choice and standing inside it is a platform on it (an
  // empty bin's floor on the ground, an empty table over the floor): the walls of the bin
  // counted as "objects" on the ground. Rims and ledges are rings or strips, not filled.
  auto filled = [&](std::size_t k) {
    std::unordered_map<std::int64_t, char> cells;
    const double c = cfg.connect_cell_m;
    for (int i : horiz[k].inliers) cells[gridKey(pts[std::size_t(i)].x(), pts[std::size_t(i)].y(), c)] = 1;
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
  return ece::Result<SupportSurface>::ok(cand[best]);
}

std::vector<int> pointsAboveSupport(const Points& pts, const SupportSurface& S, const DetectorConfig& cfg) {
  // Beyond twice the inlier band (not the support's own noise), below 2.5 m, and within
  // 15 cm of the rectangle (walls stand at its sides).
  const double thr = cfg.plane_distance_m;
  std::vector<int> up_pts;
  const RectTest inS(S);
  for (int i = 0; i < int(pts.size()); ++i) {
    const double h = heightAbove(S, pts[std::size_t(i)]);
    if (h > 2 * thr && h < 2.5 && inS(pts[std::size_t(i)].cast<double>()) < 0.15) up_pts.push_back(i);
  }
  return up_pts;
}

}  // namespace ece::perception::detail
