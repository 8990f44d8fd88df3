// Phase 3 of the general mode: walls (vertical planes standing at the support surface),
// then corners and convex edges from them (README "Algorithm", steps 4-6).
#include "services/perception/detector_internal.hpp"

#include "services/perception/geometry.hpp"

#include <iterator>

namespace ece::perception::detail {

namespace {

// Wall coordinates of p: depth in front of the face (negative behind it), position along u
// from the foot's start p0.
struct OnWall {
  double depth, along;
};
OnWall onWall(const WallPlane& w, const Eigen::Vector3d& u, const Eigen::Vector3f& p) {
  const Eigen::Vector3d q = p.cast<double>();
  return {w.inward_normal.dot(q) - w.offset, u.dot(q - w.p0)};
}

// Points well below the support in front of the wall's foot, over its length: the support
// ends in a drop before the wall (a table short of the room's wall).
bool dropsBefore(const Points& pts, const SupportSurface& S, const WallPlane& w, const Eigen::Vector3d& u,
                 const DetectorConfig& cfg) {
  std::size_t n = 0;
  for (const auto& p : pts) {
    const OnWall c = onWall(w, u, p);
    if (c.depth > 0.02 && c.depth < 1.0 && c.along >= 0 && c.along <= w.length() &&
        heightAbove(S, p) < -cfg.edge_drop_m && ++n >= cfg.edge_min_points)
      return true;
  }
  return false;
}

// What stands in front of a wall's lower part (height below h0, up to 1 m in front of its
// face): it hid the wall's foot, which then need not be seen (a room's wall behind furniture).
bool footHidden(const Points& pts, const SupportSurface& S, const WallPlane& w, const Eigen::Vector3d& u, double h0,
                const DetectorConfig& cfg) {
  std::size_t n = 0;
  for (const auto& p : pts) {
    const OnWall c = onWall(w, u, p);
    const double h = heightAbove(S, p);
    if (c.depth > 0.02 && c.depth < 1.0 && c.along >= 0 && c.along <= w.length() && h > -cfg.plane_distance_m &&
        h < h0 && ++n >= cfg.edge_min_points)
      return true;
  }
  return false;
}

// A vertical face is an object's side, not a wall, when the object continues behind it
// (README "Algorithm", step 4). Seen from above, the top at the face's upper end tells its
// thickness: a box's lid reaches back more than max_wall_thickness_m, the top of a bin's
// wall or of a board standing on a table (Fig. 6.9's corners) is a rim of 1-2 cm. Per
// tenth of the face's length, the top runs back from the face without a gap of more than
// 1.5 cm; the face's thickness is the median of those runs (another board meeting it at a
// corner runs back far, but only in the tenth at the corner). With the top out of view, the
// support surface going on behind the face (the table seen past a box) makes it an object.
// Thin objects standing upright (a 2 cm book) read as walls.
bool objectSide(const Points& pts, const ChosenSupport& support, const WallPlane& w, const Eigen::Vector3d& u,
                double top, const DetectorConfig& cfg) {
  const SupportSurface& S = support.surface;
  std::size_t support_behind = 0;
  for (int i : support.inliers) {
    const OnWall c = onWall(w, u, pts[std::size_t(i)]);
    support_behind += c.along >= 0 && c.along <= w.length() && c.depth < -0.03 && c.depth > -0.5;
  }
  std::vector<std::vector<double>> behind(10);  // depths behind the face of top points, per tenth
  for (const auto& p : pts) {
    const OnWall c = onWall(w, u, p);
    if (c.along < 0 || c.along > w.length() || c.depth > 0.005 || c.depth < -0.5) continue;
    if (std::abs(heightAbove(S, p) - top) < 0.015)
      behind[std::min<std::size_t>(9, std::size_t(c.along / w.length() * 10))].push_back(std::max(0.0, -c.depth));
  }
  std::vector<double> runs;
  for (std::vector<double>& d : behind) {
    if (d.size() < 3) continue;
    std::sort(d.begin(), d.end());
    if (d.front() > 0.015) continue;  // nothing at the face's top edge in this tenth
    double end = d.front();
    for (double x : d) {
      if (x - end > 0.015) break;
      end = x;
    }
    runs.push_back(end);
  }
  if (runs.size() >= 3) return percentile(runs, 0.5) > cfg.max_wall_thickness_m;
  return support_behind >= std::max<std::size_t>(cfg.edge_min_points, w.inliers / 20);
}

// Two accepted planes of one wall (a face fitted twice, 2.5 deg and 1 cm apart): keep the
// one with more inliers and let it span both.
std::vector<WallPlane> mergeDuplicates(std::vector<WallPlane> walls, const DetectorConfig& cfg) {
  std::sort(walls.begin(), walls.end(), [](const WallPlane& a, const WallPlane& b) { return a.inliers > b.inliers; });
  std::vector<WallPlane> out;
  for (const WallPlane& w : walls) {
    bool merged = false;
    for (WallPlane& k : out) {
      if (k.inward_normal.dot(w.inward_normal) < std::cos(2 * cfg.vertical_tolerance_deg * kPi / 180)) continue;
      const Eigen::Vector3d u = (k.p1 - k.p0).normalized();
      const double a0 = u.dot(w.p0 - k.p0), a1 = u.dot(w.p1 - k.p0);
      const double off = std::max(std::abs(k.inward_normal.dot(w.p0) - k.offset),
                                  std::abs(k.inward_normal.dot(w.p1) - k.offset));
      if (off > 0.03 || std::max(a0, a1) < -cfg.max_wall_gap_m || std::min(a0, a1) > k.length() + cfg.max_wall_gap_m)
        continue;
      const double lo = std::min({0.0, a0, a1}), hi = std::max({k.length(), a0, a1});
      const Eigen::Vector3d o = k.p0;
      k.p0 = o + u * lo;
      k.p1 = o + u * hi;
      k.top_z = std::max(k.top_z, w.top_z);
      k.inliers += w.inliers;
      merged = true;
      break;
    }
    if (!merged) out.push_back(w);
  }
  return out;
}

// One round of searches (max_walls) for vertical planes among `candidates`; accepted walls
// are appended to out.
void addWalls(const Points& pts, const std::vector<int>& candidates, const ChosenSupport& support,
              const Eigen::Vector3d& sensor_W, const DetectorConfig& cfg, std::vector<WallPlane>* out) {
  const SupportSurface& S = support.surface;
  const double thr = cfg.plane_distance_m;
  const double zs = S.height();
  const RectTest inS(S);
  std::vector<WallPlane>& walls = *out;
  std::vector<int> rest = candidates;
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
    // The dihedral angle in free space between the support and the fitted face.
    w.support_angle_deg = 180.0 - std::acos(std::clamp(n.dot(S.normal()), -1.0, 1.0)) * 180.0 / kPi;
    if (h1 < cfg.min_wall_height_m || w.length() < cfg.min_wall_length_m) continue;
    // Adjacent to the support surface: the foot comes within max_wall_gap of the rectangle,
    // or farther (up to 1 m) where nothing drops below the support in between: the
    // support's rectangle was cut short by what hid the floor (a room scan's furniture).
    double gap = 1e9;
    for (int s = 0; s <= 20; ++s) gap = std::min(gap, inS(w.p0 + (w.p1 - w.p0) * (s / 20.0)));
    if (gap > cfg.max_wall_gap_m && (gap > 1.0 || dropsBefore(pts, S, w, u, cfg))) continue;
    // The foot reaches down to the support; or, for a wall at the support's boundary or
    // beyond it, is hidden behind what stands in front of it (a box's face inside the
    // support whose lower part another box hides is no wall).
    if (h0 > cfg.max_wall_gap_m && (h0 > 1.0 || gap < -cfg.max_wall_gap_m || !footHidden(pts, S, w, u, h0, cfg)))
      continue;
    if (objectSide(pts, support, w, u, h1, cfg)) continue;
    walls.push_back(w);
  }
}

}  // namespace

// Vertical planes among the points above the support surface near its extent, with the
// same component/refit scheme as the horizontal planes: first within 15 cm of its rectangle
// (walls stand at its sides), then, with max_walls searches of their own, farther out up to
// 1 m (a wall beyond a floor whose view furniture cut short), so that what stands farther
// out (an arm, a tote beside a bin) does not use up the searches for the walls at its sides.
std::vector<WallPlane> findWalls(const Points& pts, const std::vector<int>& above, const ChosenSupport& support,
                                 const Eigen::Vector3d& sensor_W, const DetectorConfig& cfg) {
  const RectTest inS(support.surface);
  std::vector<int> near, far;
  for (int i : above) (inS(pts[std::size_t(i)].cast<double>()) < 0.15 ? near : far).push_back(i);
  std::vector<WallPlane> walls;
  for (const std::vector<int>* set : {&near, &far}) addWalls(pts, *set, support, sensor_W, cfg, &walls);
  return mergeDuplicates(std::move(walls), cfg);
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
