// Phase 3 of the general mode: walls (vertical planes standing at the support surface),
// then corners and convex edges from them (README "Algorithm", steps 4-6).
#include "services/perception/detector_internal.hpp"

#include "services/perception/geometry.hpp"

#include <iterator>

namespace ece::perception::detail {

// Vertical planes among the points above the support surface near its extent, with the
// same component/refit scheme as the horizontal planes.
std::vector<WallPlane> findWalls(const Points& pts, const std::vector<int>& above, const SupportSurface& S,
                                 const Eigen::Vector3d& sensor_W, const DetectorConfig& cfg) {
  const double thr = cfg.plane_distance_m;
  const double zs = S.height();
  const RectTest inS(S);
  std::vector<WallPlane> walls;
  std::vector<int> rest = above;
  for (int k = 0; k < cfg.max_walls && rest.size() >= cfg.min_wall_points; ++k) {
    auto pl = ransac(pts, rest, PlaneModel::kParallelToAxis, kUp, cfg.vertical_tolerance_deg, cfg, thr);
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
    if (pl->n.dot(sensor_W) - pl->d < 0) {
      pl->n = -pl->n;
      pl->d = -pl->d;
    }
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
    walls.push_back(w);
  }
  return walls;
}

void addCornersAndEdges(const Points& pts, const DetectorConfig& cfg, SceneGeometry& g) {
  const SupportSurface& S = g.support;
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
      if (out > 0.01 && out < 0.8 && s > 0 && s < len && heightAbove(S, p) < -cfg.edge_drop_m &&
          ++n >= cfg.edge_min_points)
        break;
    }
    if (n >= cfg.edge_min_points) edges.push_back(e);
  }
  g.edges = std::move(edges);
}

}  // namespace ece::perception::detail
