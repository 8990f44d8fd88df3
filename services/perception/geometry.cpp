#include "services/perception/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace ece::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// A rotation with the given (unit, orthogonal) x and z axes.
Eigen::Isometry3d frame(const Eigen::Vector3d& origin, const Eigen::Vector3d& x, const Eigen::Vector3d& z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = origin;
  return X;
}

Eigen::Vector3d horizontal(const Eigen::Vector3d& v) {
  Eigen::Vector3d h(v.x(), v.y(), 0);
  return h.normalized();
}

ece::EceNode node(const std::string& id, ece::EcKind kind) {
  ece::EceNode n;
  n.id = id;
  n.kind = kind;
  return n;
}

}  // namespace

Rect2d minAreaRect(const std::vector<Eigen::Vector2d>& points) {
  Rect2d best;
  if (points.empty()) return best;
  const std::vector<Eigen::Vector2d> h = convexHull(points);
  if (h.size() < 3) {
    const Eigen::Vector2d a = h.front(), b = h.back();
    best.centre = (a + b) / 2;
    if ((b - a).norm() > 0) best.axis_x = (b - a).normalized();
    best.size = Eigen::Vector2d((b - a).norm(), 0);
    return best;
  }
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d e = h[(i + 1) % h.size()] - h[i];
    if (e.norm() < 1e-12) continue;
    const Eigen::Vector2d ax = e.normalized(), ay(-ax.y(), ax.x());
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& p : h) {
      const double x = p.dot(ax), y = p.dot(ay);
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
    const double area = (x1 - x0) * (y1 - y0);
    if (area < best_area) {
      best_area = area;
      best.centre = ax * (x0 + x1) / 2 + ay * (y0 + y1) / 2;
      if (x1 - x0 >= y1 - y0) {
        best.axis_x = ax;
        best.size = Eigen::Vector2d(x1 - x0, y1 - y0);
      } else {
        best.axis_x = ay;
        best.size = Eigen::Vector2d(y1 - y0, x1 - x0);
      }
    }
  }
  // A canonical direction (x axis in the half plane x > 0) makes results comparable.
  if (best.axis_x.x() < 0 || (best.axis_x.x() == 0 && best.axis_x.y() < 0)) best.axis_x = -best.axis_x;
  return best;
}

Rect2d pileRect(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& support_x_axis) {
  const Rect2d tight = minAreaRect(points);
  if (points.empty() || support_x_axis.norm() < 1e-9) return tight;
  const Eigen::Vector2d ax = support_x_axis.normalized(), ay(-ax.y(), ax.x());
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& p : points) {
    x0 = std::min(x0, p.dot(ax));
    x1 = std::max(x1, p.dot(ax));
    y0 = std::min(y0, p.dot(ay));
    y1 = std::max(y1, p.dot(ay));
  }
  if (tight.size.prod() < 0.6 * (x1 - x0) * (y1 - y0)) return tight;
  Rect2d r;
  r.centre = ax * (x0 + x1) / 2 + ay * (y0 + y1) / 2;
  r.axis_x = ax;
  r.size = Eigen::Vector2d(x1 - x0, y1 - y0);
  return r;
}

double headingDeg(const Eigen::Vector3d& d) {
  double a = std::atan2(d.y(), d.x()) * 180.0 / kPi;
  if (a < 0) a += 360.0;
  return a;
}

std::vector<int> orientationSet(double centre_deg, double tolerance_deg, int step_deg) {
  std::vector<int> out;
  if (step_deg <= 0) return out;
  for (int a = 0; a < 360; a += step_deg) {
    double diff = std::fmod(std::abs(a - centre_deg), 360.0);
    diff = std::min(diff, 360.0 - diff);
    if (diff <= tolerance_deg + 1e-9) out.push_back(a);
  }
  return out;
}

void deriveCornersAndEdges(SceneGeometry& g, double max_gap_m, double side_tolerance_m) {
  g.corners.clear();
  g.edges.clear();
  const double zs = g.support.height();
  for (std::size_t a = 0; a < g.walls.size(); ++a) {
    for (std::size_t b = a + 1; b < g.walls.size(); ++b) {
      const WallPlane& A = g.walls[a];
      const WallPlane& B = g.walls[b];
      const Eigen::Vector2d na = A.inward_normal.head<2>().normalized(), nb = B.inward_normal.head<2>().normalized();
      if (std::abs(na.dot(nb)) > std::cos(30 * kPi / 180)) continue;  // parallel walls never meet
      Eigen::Matrix2d M;
      M << na.transpose(), nb.transpose();
      const Eigen::Vector2d c2 = M.inverse() * Eigen::Vector2d(A.offset, B.offset);
      const Eigen::Vector3d c(c2.x(), c2.y(), zs);
      auto nearEnd = [&](const WallPlane& w, Eigen::Vector3d& far_end) {
        const double d0 = (c - w.p0).head<2>().norm(), d1 = (c - w.p1).head<2>().norm();
        far_end = d0 < d1 ? w.p1 : w.p0;
        return std::min(d0, d1) <= max_gap_m;
      };
      Eigen::Vector3d fa, fb;
      if (!nearEnd(A, fa) || !nearEnd(B, fb)) continue;
      const Eigen::Vector3d da = horizontal(fa - c), db = horizontal(fb - c);
      const double theta = std::acos(std::clamp(da.dot(db), -1.0, 1.0)) * 180 / kPi;
      // Concave (inside) corner: each wall runs into the other's free side.
      const bool concave = da.head<2>().dot(nb) > 0;
      Corner k;
      k.position = c;
      k.angle_deg = concave ? theta : 360.0 - theta;
      k.bisector = (concave ? 1.0 : -1.0) * horizontal(da + db);
      k.wall_a = int(a);
      k.wall_b = int(b);
      g.corners.push_back(k);
    }
  }
  const Eigen::Isometry3d& X = g.support.X_WS;
  const double hl = g.support.size.x() / 2, hw = g.support.size.y() / 2;
  if (hl <= 0 || hw <= 0) return;
  const Eigen::Vector3d mid[4] = {{hl, 0, 0}, {-hl, 0, 0}, {0, hw, 0}, {0, -hw, 0}};
  const Eigen::Vector3d out[4] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d o = horizontal(X.linear() * out[k]);
    const Eigen::Vector3d along =
        horizontal(X.linear() * (k < 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX()));
    const double half_len = k < 2 ? hw : hl;
    const Eigen::Vector3d m = X * mid[k];
    bool walled = false;
    for (const WallPlane& w : g.walls) {
      if (w.inward_normal.dot(-o) < std::cos(15 * kPi / 180)) continue;
      if (std::abs(w.inward_normal.dot(m) - w.offset) > side_tolerance_m) continue;
      const double s0 = (w.p0 - m).dot(along), s1 = (w.p1 - m).dot(along);
      const double overlap = std::min(std::max(s0, s1), half_len) - std::max(std::min(s0, s1), -half_len);
      if (overlap > 0.3 * 2 * half_len) walled = true;
    }
    if (!walled) g.edges.push_back({m - along * half_len, m + along * half_len, o});
  }
}

ece::EceGraph buildGraph(const SceneGeometry& g, const GraphParams& p) {
  ece::EceGraph graph;
  const double h = p.hand.finger_length_m;  // palm-centre heights above the surface that exploit an EC
  const double zs = g.support.height();
  const std::vector<int> all = orientationSet(0, 180, p.orientation_step_deg);

  ece::EceNode s = node("surface", ece::EcKind::kSurface);
  s.X_WN = g.support.X_WS;
  s.hand_region.X_WB = g.support.X_WS * Eigen::Translation3d(0, 0, h / 2);
  s.hand_region.half_extents_m = Eigen::Vector3d(g.support.size.x() / 2, g.support.size.y() / 2, h / 2);
  s.orientations_deg = all;
  s.extent_m = g.support.size.maxCoeff();
  graph.nodes.push_back(s);

  for (std::size_t i = 0; i < g.walls.size(); ++i) {
    const WallPlane& w = g.walls[i];
    ece::EceNode n = node("wall_" + std::to_string(i), ece::EcKind::kWall);
    const Eigen::Vector3d normal = horizontal(w.inward_normal);
    const Eigen::Vector3d foot = (w.p0 + w.p1) / 2;
    n.X_WN = frame(foot, kUp.cross(normal), normal);  // x along the wall, y up, z into free space
    // Box axes (along, normal, up) must be right-handed.
    const Eigen::Vector3d along = normal.cross(kUp);
    Eigen::Isometry3d B = Eigen::Isometry3d::Identity();
    B.linear().col(0) = along;
    B.linear().col(1) = normal;
    B.linear().col(2) = kUp;
    B.translation() = Eigen::Vector3d(foot.x(), foot.y(), zs) + normal * (p.wall_region_depth_m / 2) + kUp * (h / 2);
    n.hand_region.X_WB = B;
    n.hand_region.half_extents_m = Eigen::Vector3d(w.length() / 2, p.wall_region_depth_m / 2, h / 2);
    n.orientations_deg = orientationSet(headingDeg(-normal), p.wall_yaw_tolerance_deg, p.orientation_step_deg);
    n.corner_angle_deg = 180.0;  // a single wall is a corner of 180 deg (Sec. 6.2.2, GraspProbability)
    n.extent_m = w.length();
    n.height_m = std::max(0.0, w.top_z - zs);
    n.support_angle_deg = w.support_angle_deg;
    graph.nodes.push_back(n);
  }

  for (std::size_t i = 0; i < g.corners.size(); ++i) {
    const Corner& c = g.corners[i];
    ece::EceNode n = node("corner_" + std::to_string(i), ece::EcKind::kCorner);
    const Eigen::Vector3d b = horizontal(c.bisector);
    n.X_WN = frame(c.position, kUp.cross(b), b);
    const double sz = p.corner_region_size_m;
    n.hand_region.X_WB =
        frame(Eigen::Vector3d(c.position.x(), c.position.y(), zs) + b * (sz / 2) + kUp * (h / 2), b, kUp);
    n.hand_region.half_extents_m = Eigen::Vector3d(sz / 2, sz / 2, h / 2);
    n.orientations_deg = orientationSet(headingDeg(-b), p.corner_yaw_tolerance_deg, p.orientation_step_deg);
    n.corner_angle_deg = c.angle_deg;
    graph.nodes.push_back(n);
  }

  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const ConvexEdge& e = g.edges[i];
    ece::EceNode n = node("edge_" + std::to_string(i), ece::EcKind::kEdge);
    const Eigen::Vector3d o = horizontal(e.outward);
    const Eigen::Vector3d mid = (e.p0 + e.p1) / 2;
    n.X_WN = frame(mid, kUp.cross(o), o);  // z: off the surface
    const Eigen::Vector3d along = o.cross(kUp);
    Eigen::Isometry3d B = Eigen::Isometry3d::Identity();
    B.linear().col(0) = along;
    B.linear().col(1) = o;
    B.linear().col(2) = kUp;
    B.translation() = Eigen::Vector3d(mid.x(), mid.y(), zs) + kUp * (h / 2);  // straddles the edge
    n.hand_region.X_WB = B;
    n.hand_region.half_extents_m = Eigen::Vector3d((e.p1 - e.p0).norm() / 2, p.wall_region_depth_m / 2, h / 2);
    n.orientations_deg = orientationSet(headingDeg(o), p.edge_yaw_tolerance_deg, p.orientation_step_deg);
    n.extent_m = (e.p1 - e.p0).norm();
    graph.nodes.push_back(n);
  }

  for (std::size_t i = 0; i < g.clusters.size(); ++i) {
    const ObjectCluster& c = g.clusters[i];
    const bool pile = c.cardinality > 1;
    ece::EceNode n =
        node((pile ? "pile_" : "object_") + std::to_string(i), pile ? ece::EcKind::kPile : ece::EcKind::kObject);
    n.X_WN = c.box.X_WB;
    n.hand_region = c.box;
    n.orientations_deg = all;
    n.pile_cardinality = c.cardinality;
    n.object_type = c.object_type;
    graph.nodes.push_back(n);
  }
  ece::buildEdges(graph, p.hand);
  return graph;
}

}  // namespace ece::perception
