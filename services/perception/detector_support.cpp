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

// The support surface is the surface that carries the objects (README "Algorithm", step 3):
//  1. Of the horizontal planes below the sensor, each "carries" the object-like points
//     (off every horizontal plane, 1.2 cm to 0.5 m above it) over its interior (a 1.5 cm
//     border excluded, so that walls rising at a floor's boundary do not count).
//  2. A plane stands on another when it is higher, filled (not a rim or a strip) and its
//     centre lies inside the other's rectangle: a box top on a table, a bin floor on the
//     ground, a table over the floor.
//  3. The choice starts at the highest plane that stands on no other and carries objects.
//  4. A plane standing on the choice replaces it when it is a container floor (walls rise
//     along at least half of its boundary) or as large as a work surface (short side >=
//     support_min_platform_m), and it carries objects itself or the choice carries nothing
//     but it (an empty bin, an empty table over the floor). A box top is neither, whatever
//     stands on it (stacked boxes), so the table stays the support.
// Known limit: a single large box alone on a table reads as an empty table over the floor.
ece::Result<ChosenSupport> chooseSupport(const Points& pts, std::vector<Plane> horiz,
                                          const std::vector<int>& off_planes, const Eigen::Vector3d& sensor_W,
                                          const DetectorConfig& cfg) {
  // A support surface lies below the sensor (a ceiling is horizontal too).
  horiz.erase(
      std::remove_if(horiz.begin(), horiz.end(), [&](const Plane& pl) { return pl.n.dot(sensor_W) - pl.d < 0.05; }),
      horiz.end());
  if (horiz.empty())
    return ece::Result<ChosenSupport>::fail("no support surface: every horizontal plane lies above the sensor");
  const std::size_t n = horiz.size();
  std::vector<SupportSurface> cand;
  std::vector<std::vector<int>> carried(n);  // object-like points over each plane's interior
  for (std::size_t k = 0; k < n; ++k) {
    cand.push_back(supportFrom(pts, horiz[k]));
    const RectTest inside(cand[k]);
    for (int i : off_planes) {
      const auto& p = pts[std::size_t(i)];
      const double h = heightAbove(cand[k], p);
      if (h > cfg.object_min_height_m && h < cfg.max_object_height_m && inside(p.cast<double>()) < -0.015)
        carried[k].push_back(i);
    }
  }
  const std::size_t min_carried = std::max<std::size_t>(10, cfg.min_cluster_points / 2);
  const auto carries = [&](std::size_t k) { return carried[k].size() >= min_carried; };
  auto filled = [&](std::size_t k) {
    std::unordered_map<std::int64_t, char> cells;
    const double c = cfg.connect_cell_m;
    for (int i : horiz[k].inliers) cells[gridKey(pts[std::size_t(i)].x(), pts[std::size_t(i)].y(), c)] = 1;
    return double(cells.size()) * c * c / std::max(1e-9, cand[k].size.prod());
  };
  std::vector<char> is_filled(n);
  for (std::size_t k = 0; k < n; ++k) is_filled[k] = filled(k) >= 0.4;
  const auto standsOn = [&](std::size_t k, std::size_t j) {
    return k != j && is_filled[k] && cand[k].height() > cand[j].height() + 0.005 &&
           RectTest(cand[j])(cand[k].X_WS.translation()) <= 0;
  };
  // Walls rise along the boundary: of 40 stretches of the rectangle's perimeter, the share
  // with points 2-50 cm above the plane within 4 cm of it (rims and outer faces included).
  const auto walled = [&](std::size_t k) {
    const SupportSurface& S = cand[k];
    const Eigen::Isometry3d S_inv = S.X_WS.inverse();
    const double hx = S.size.x() / 2, hy = S.size.y() / 2, perimeter = 4 * (hx + hy);
    std::vector<char> seen(40, 0);
    for (int i : off_planes) {
      const auto& p = pts[std::size_t(i)];
      const double h = heightAbove(S, p);
      if (h < 0.02 || h > 0.5) continue;
      const Eigen::Vector3d q = S_inv * p.cast<double>();
      // The nearest side (+x, +y, -x, -y, counter-clockwise): distance, position along it.
      const double dist[4] = {std::abs(q.x() - hx), std::abs(q.y() - hy), std::abs(q.x() + hx), std::abs(q.y() + hy)};
      const double along[4] = {q.y() + hy, hx - q.x(), hy - q.y(), q.x() + hx};
      const double len[4] = {2 * hy, 2 * hx, 2 * hy, 2 * hx};
      const int side = int(std::min_element(dist, dist + 4) - dist);
      if (dist[side] > 0.04 || along[side] < -0.04 || along[side] > len[side] + 0.04) continue;
      double start = 0;
      for (int j = 0; j < side; ++j) start += len[j];
      const double at = start + std::clamp(along[side], 0.0, len[side]);
      seen[std::min<std::size_t>(39, std::size_t(at / perimeter * 40))] = 1;
    }
    return std::count(seen.begin(), seen.end(), 1) >= 20;
  };
  // 3. The highest free-standing plane that carries objects (else the largest plane).
  std::size_t best = n;
  for (std::size_t k = 0; k < n; ++k) {
    bool on_other = false;
    for (std::size_t j = 0; j < n; ++j) on_other |= standsOn(k, j);
    if (!on_other && carries(k) && (best == n || cand[k].height() > cand[best].height())) best = k;
  }
  if (best == n) best = 0;
  // 4. Platforms on the choice.
  const auto onlyCarries = [&](std::size_t c, std::size_t k) {  // all c carries stands within k's footprint
    const RectTest in_k(cand[k]);
    std::size_t outside = 0;
    for (int i : carried[c]) outside += in_k(pts[std::size_t(i)].cast<double>()) > 0.05;
    return outside < min_carried;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (!standsOn(k, best)) continue;
      const bool platform = cand[k].size.minCoeff() >= cfg.support_min_platform_m || walled(k);
      if (!platform || !(carries(k) || onlyCarries(best, k))) continue;
      best = k;
      changed = true;
      break;
    }
  }
  return ece::Result<ChosenSupport>::ok(ChosenSupport{cand[best], std::move(horiz[best].inliers)});
}

std::vector<int> pointsAboveSupport(const Points& pts, const SupportSurface& S, const DetectorConfig& cfg) {
  // Beyond twice the inlier band (not the support's own noise), below 2.5 m, and within
  // 1 m of the rectangle: walls stand at its sides, or up to 1 m beyond where the view of
  // the support was cut short (findWalls).
  const double thr = cfg.plane_distance_m;
  std::vector<int> up_pts;
  const RectTest inS(S);
  for (int i = 0; i < int(pts.size()); ++i) {
    const double h = heightAbove(S, pts[std::size_t(i)]);
    if (h > 2 * thr && h < 2.5 && inS(pts[std::size_t(i)].cast<double>()) < 1.0) up_pts.push_back(i);
  }
  return up_pts;
}

}  // namespace ece::perception::detail
