// The bin-picking ECE graph of Fig. 6.14 (Sec. 6.2.3, Ocado use case), built in code:
// the figure shows wall (W), corner (C), surface (S) and pile (P) nodes of one bin with
// the pile beside one wall (the bin was tilted 5 deg so the pile stays there).
#include "services/grasp_planner/bin_picking.hpp"

#include "services/grasp_planner/grasp_planner.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <vector>

namespace ece::grasp {

namespace {

// A frame whose z axis is the given horizontal EC normal and whose y axis is world up.
Eigen::Isometry3d horizontalNormalFrame(const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z = normal.normalized();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitZ();
  X.linear().col(0) = y.cross(z);
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = p;
  return X;
}

OrientedBox axisBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  OrientedBox b;
  b.X_WB.translation() = centre;
  b.half_extents_m = half;
  return b;
}

// Yaws within +-45 deg of the direction against the EC normal, in 15 deg steps.
std::vector<int> yawsFacing(const Eigen::Vector3d& normal) {
  const double deg = std::atan2(-normal.y(), -normal.x()) * 180.0 / M_PI;
  const int centre = 15 * static_cast<int>(std::lround(deg / 15.0));  // on the surface's 15 deg grid
  std::vector<int> out;
  for (int k = -3; k <= 3; ++k) out.push_back((((centre + 15 * k) % 360) + 360) % 360);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> allYaws() {
  std::vector<int> out;
  for (int a = 0; a < 360; a += 15) out.push_back(a);
  return out;
}

}  // namespace

EceGraph makeBinPickingGraph(int pile_cardinality, const std::string& object_type, const HandParams& hand) {
  // A 0.60 x 0.40 m tote, 0.20 m deep (Ocado-style; the thesis gives no dimensions).
  constexpr double hx = 0.30;
  constexpr double hy = 0.20;
  constexpr double band = 0.05;  // depth of the hand region in front of a wall
  constexpr double depth = 0.20;
  EceGraph g;
  g.frame_id = "world";

  EceNode s;
  s.id = "S";
  s.kind = EcKind::kSurface;
  s.hand_region = axisBox({0, 0, 0.03}, {hx, hy, 0.03});
  s.orientations_deg = allYaws();
  s.extent_m = 2 * hx;
  g.nodes.push_back(s);

  // Walls W0 (-x, the one the pile rests against), W1 (+y), W2 (+x), W3 (-y).
  const Eigen::Vector3d wall_normals[4] = {{1, 0, 0}, {0, -1, 0}, {-1, 0, 0}, {0, 1, 0}};
  const Eigen::Vector3d wall_points[4] = {{-hx, 0, 0}, {0, hy, 0}, {hx, 0, 0}, {0, -hy, 0}};
  for (int i = 0; i < 4; ++i) {
    EceNode w;
    w.id = "W" + std::to_string(i);
    w.kind = EcKind::kWall;
    w.X_WN = horizontalNormalFrame(wall_points[i], wall_normals[i]);
    const bool along_y = std::abs(wall_normals[i].x()) > 0.5;
    const Eigen::Vector3d half = along_y ? Eigen::Vector3d(band / 2, hy, band) : Eigen::Vector3d(hx, band / 2, band);
    w.hand_region = axisBox(wall_points[i] + wall_normals[i] * (band / 2) + Eigen::Vector3d(0, 0, band), half);
    w.orientations_deg = yawsFacing(wall_normals[i]);
    w.extent_m = along_y ? 2 * hy : 2 * hx;
    w.height_m = depth;
    g.nodes.push_back(w);
  }
  // Corners C0 (-x,-y), C1 (-x,+y), C2 (+x,+y), C3 (+x,-y): 90 deg concave.
  const Eigen::Vector3d corner_points[4] = {{-hx, -hy, 0}, {-hx, hy, 0}, {hx, hy, 0}, {hx, -hy, 0}};
  for (int i = 0; i < 4; ++i) {
    EceNode c;
    c.id = "C" + std::to_string(i);
    c.kind = EcKind::kCorner;
    // Interior bisector of the two walls meeting there (45 deg to each wall normal).
    const Eigen::Vector3d bisector =
        Eigen::Vector3d(corner_points[i].x() < 0 ? 1 : -1, corner_points[i].y() < 0 ? 1 : -1, 0).normalized();
    c.X_WN = horizontalNormalFrame(corner_points[i], bisector);
    const Eigen::Vector3d inward(corner_points[i].x() < 0 ? band : -band, corner_points[i].y() < 0 ? band : -band, 0);
    c.hand_region = axisBox(corner_points[i] + inward + Eigen::Vector3d(0, 0, band), {band, band, band});
    c.orientations_deg = yawsFacing(bisector);
    c.corner_angle_deg = 90.0;
    g.nodes.push_back(c);
  }
  // The pile beside W0, its size growing with the cardinality like the frame of Sec.
  // 6.1.3 (0.77 |Pile| + 11.15 cm side).
  EceNode p;
  p.id = "P";
  p.kind = EcKind::kPile;
  const double side = std::min((0.77 * pile_cardinality + 11.15) / 100.0, 2 * hy);
  p.X_WN.translation() = Eigen::Vector3d(-hx + side / 2, 0, 0.03);
  p.hand_region = axisBox(p.X_WN.translation(), {side / 2, side / 2, 0.03});
  p.orientations_deg = allYaws();
  p.pile_cardinality = pile_cardinality;
  p.object_type = object_type;
  g.nodes.push_back(p);

  buildEdges(g, hand);
  return g;
}

EceGraph makeDenseGraph(int nodes, int edges, std::uint64_t seed) {
  EceGraph g;
  g.frame_id = "world";
  const int surfaces = std::max(1, nodes / 100);
  for (int i = 0; i < nodes; ++i) {
    EceNode n;
    n.id = std::to_string(i);
    const Eigen::Vector3d p(0.01 * (i % 100), 0.01 * (i / 100), 0.0);
    n.X_WN.translation() = p;
    n.hand_region = axisBox(p, {0.05, 0.05, 0.05});
    n.orientations_deg = allYaws();
    if (i < surfaces) {
      n.id = "S" + n.id;
      n.kind = EcKind::kSurface;
      n.hand_region.half_extents_m = Eigen::Vector3d(0.5, 0.5, 0.02);
      n.extent_m = 1.0;
    } else if (i % 3 == 0) {
      n.id = "W" + n.id;
      n.kind = EcKind::kWall;
      n.X_WN = horizontalNormalFrame(p, Eigen::Vector3d(-1, 0, 0));
      n.extent_m = 0.6;
    } else if (i % 3 == 1) {
      n.id = "C" + n.id;
      n.kind = EcKind::kCorner;
      n.X_WN = horizontalNormalFrame(p, Eigen::Vector3d(1, 1, 0));
      n.corner_angle_deg = 90.0;
    } else {
      n.id = "P" + n.id;
      n.kind = EcKind::kPile;
      n.pile_cardinality = 5 + i % 20;
      n.object_type = "tennis_ball_60g";
    }
    g.nodes.push_back(std::move(n));
  }
  // splitmix64, so that the graph is the same with every standard library.
  std::uint64_t x = 0x9E3779B97F4A7C15ull * (seed + 1);
  const auto rnd = [&x](int m) {
    x += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<int>((z ^ (z >> 31)) % static_cast<std::uint64_t>(m));
  };
  const auto n = static_cast<std::size_t>(nodes);
  std::vector<char> used(n * n, 0);
  const std::size_t pairs = n * (n - 1) / 2;
  while (static_cast<int>(g.edges.size()) + 1 < edges && g.edges.size() / 2 < pairs) {
    const int a = rnd(nodes);
    const int b = rnd(nodes);
    if (a == b || used[static_cast<std::size_t>(a) * n + b]) continue;
    used[static_cast<std::size_t>(a) * n + b] = used[static_cast<std::size_t>(b) * n + a] = 1;
    g.edges.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b)});
    g.edges.push_back({static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(a)});
  }
  return g;
}

Result<OrderPrediction> predictOrderAttempts(const GraspPlanner& planner, const GraspRequest& request, int items,
                                             int initial_pile) {
  using R = Result<OrderPrediction>;
  if (items < 1) return R::fail("items must be >= 1");
  if (initial_pile < items) return R::fail("initial_pile must be >= items");
  const EndEffector* ee = planner.config().model.endEffector(request.end_effector);
  if (!ee) return R::fail("end_effector \"" + request.end_effector + "\" is not in the grasp model");
  OrderPrediction out;
  // p(n) for every pile size the order can leave, from the planner itself.
  std::map<int, double> p;
  for (int n = initial_pile; n > initial_pile - items; --n) {
    const GraspPlanResult r = planner.plan(makeBinPickingGraph(n, request.object_type), request);
    if (!r.success) return R::fail("pile of " + std::to_string(n) + ": " + r.error);
    p[n] = r.strategy.probability;
    out.success_by_remaining.push_back(r.strategy.probability);
    if (n == initial_pile) out.first_strategy = r.strategy.describe();
  }
  // E(k, n): attempts still expected with k objects to go and n in the pile.
  //   k = 1:  E = 1 / (p (1 - mu))          (two objects are dropped back: no progress)
  //   k >= 2: E = (1 + p (1 - mu) E(k - 1, n - 1) + p mu E(k - 2, n - 2)) / p
  std::map<std::pair<int, int>, double> memo;
  const std::function<double(int, int)> expected = [&](int k, int n) -> double {
    if (k <= 0) return 0.0;
    if (const auto it = memo.find({k, n}); it != memo.end()) return it->second;
    const double pn = p.at(n);
    const double mu = n >= 2 ? ee->multi_object_rate : 0.0;
    double e = std::numeric_limits<double>::infinity();
    if (k == 1) {
      if (pn * (1.0 - mu) > 0.0) e = 1.0 / (pn * (1.0 - mu));
    } else if (pn > 0.0) {
      e = (1.0 + pn * (1.0 - mu) * expected(k - 1, n - 1) + pn * mu * expected(k - 2, n - 2)) / pn;
    }
    memo[{k, n}] = e;
    return e;
  };
  out.attempts = expected(items, initial_pile);
  if (!std::isfinite(out.attempts)) return R::fail("the order cannot be completed (a grasp probability is 0)");
  return R::ok(std::move(out));
}

}  // namespace ece::grasp
