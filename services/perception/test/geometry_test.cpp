#include "services/perception/geometry.hpp"
#include "services/perception/graph_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace ece::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Geometry, MinAreaRectOfRotatedRectangle) {
  std::vector<Eigen::Vector2d> pts;
  const double a = 30 * kPi / 180;
  const Eigen::Vector2d ax(std::cos(a), std::sin(a)), ay(-std::sin(a), std::cos(a));
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 10; ++j)
      pts.push_back(Eigen::Vector2d(1, 2) + ax * (-0.3 + 0.03 * i) + ay * (-0.1 + 0.02 * j));
  const Rect2d r = minAreaRect(pts);
  EXPECT_NEAR(r.size.x(), 0.6, 1e-9);
  EXPECT_NEAR(r.size.y(), 0.2, 1e-9);
  EXPECT_NEAR(std::abs(r.axis_x.dot(ax)), 1.0, 1e-9);
  EXPECT_TRUE(r.centre.isApprox(Eigen::Vector2d(1, 2), 1e-9));
  // pileRect takes the tight box for this rotated slab (41 % of the aligned area) but keeps
  // the support axes for a round blob, whose minimal rectangles are all about equal.
  EXPECT_NEAR(std::abs(pileRect(pts, Eigen::Vector2d::UnitX()).axis_x.dot(ax)), 1.0, 1e-9);
  std::vector<Eigen::Vector2d> disc;
  for (int i = 0; i < 64; ++i)
    disc.emplace_back(0.05 * std::cos(2 * kPi * i / 64 + 0.1), 0.05 * std::sin(2 * kPi * i / 64 + 0.1));
  const Rect2d aligned = pileRect(disc, Eigen::Vector2d::UnitX());
  EXPECT_NEAR(aligned.axis_x.x(), 1.0, 1e-12);
  EXPECT_LT(aligned.centre.norm(), 1e-3);
  EXPECT_LT(minAreaRect({}).size.norm(), 1e-12);
}

TEST(Geometry, OrientationSets) {
  EXPECT_EQ(orientationSet(0, 30, 15), (std::vector<int>{0, 15, 30, 330, 345}));
  EXPECT_EQ(orientationSet(90, 0, 15), (std::vector<int>{90}));
  EXPECT_EQ(orientationSet(0, 180, 90), (std::vector<int>{0, 90, 180, 270}));
  EXPECT_NEAR(headingDeg({0, -1, 0}), 270, 1e-12);
}

// A 0.6 x 0.4 bin: four walls, corners of 90 deg; an L of two walls seen from outside: 270.
SceneGeometry bin() {
  SceneGeometry g;
  g.support.size = {0.6, 0.4};
  const double L = 0.3, W = 0.2;
  auto wall = [](Eigen::Vector3d n, Eigen::Vector3d p0, Eigen::Vector3d p1) {
    WallPlane w;
    w.inward_normal = n;
    w.offset = n.dot(p0);
    w.p0 = p0;
    w.p1 = p1;
    w.top_z = 0.18;
    return w;
  };
  g.walls.push_back(wall({-1, 0, 0}, {L, -W, 0}, {L, W, 0}));
  g.walls.push_back(wall({1, 0, 0}, {-L, -W, 0}, {-L, W, 0}));
  g.walls.push_back(wall({0, -1, 0}, {-L, W, 0}, {L, W, 0}));
  g.walls.push_back(wall({0, 1, 0}, {-L, -W, 0}, {L, -W, 0}));
  return g;
}

TEST(Geometry, BinCornersAndNoEdges) {
  SceneGeometry g = bin();
  deriveCornersAndEdges(g);
  ASSERT_EQ(g.corners.size(), 4u);
  for (const Corner& c : g.corners) {
    EXPECT_NEAR(c.angle_deg, 90, 1e-9);
    // The bisector points into the bin.
    EXPECT_LT((c.position + c.bisector * 0.1).head<2>().norm(), c.position.head<2>().norm());
  }
  EXPECT_TRUE(g.edges.empty());
}

TEST(Geometry, OutsideCornerIs270AndOpenSidesAreEdges) {
  // A box standing on a table seen from outside: its two outer faces, normals away from the box.
  SceneGeometry g;
  g.support.size = {1.0, 1.0};
  WallPlane a, b;
  a.inward_normal = {1, 0, 0};  // face x = 0.1, the box occupies x < 0.1, y < 0.1
  a.offset = 0.1;
  a.p0 = {0.1, -0.3, 0};
  a.p1 = {0.1, 0.1, 0};
  b.inward_normal = {0, 1, 0};
  b.offset = 0.1;
  b.p0 = {-0.3, 0.1, 0};
  b.p1 = {0.1, 0.1, 0};
  g.walls = {a, b};
  deriveCornersAndEdges(g);
  ASSERT_EQ(g.corners.size(), 1u);
  EXPECT_NEAR(g.corners[0].angle_deg, 270, 1e-9);
  EXPECT_TRUE(g.corners[0].bisector.isApprox(Eigen::Vector3d(1, 1, 0).normalized()));
  EXPECT_EQ(g.edges.size(), 4u);  // no wall runs along the table's sides
}

TEST(Geometry, GraphOfABinWithAPileInACorner) {
  SceneGeometry g = bin();
  deriveCornersAndEdges(g);
  ObjectCluster pile;
  pile.box.X_WB.translation() = Eigen::Vector3d(-0.22, -0.13, 0.03);
  pile.box.half_extents_m = {0.07, 0.06, 0.03};
  pile.cardinality = 7;
  pile.object_type = "tennis_ball_60g";
  g.clusters.push_back(pile);
  const GraphParams p;
  const ece::EceGraph graph = buildGraph(g, p);
  EXPECT_TRUE(ece::validate(graph)) << ece::validate(graph).error();
  ASSERT_EQ(graph.nodes.size(), 1u + 4 + 4 + 1);
  const auto s = *graph.find("surface"), pl = *graph.find("pile_0");
  EXPECT_EQ(graph.nodes[pl].kind, ece::EcKind::kPile);
  EXPECT_TRUE(graph.hasEdge(s, pl) && graph.hasEdge(pl, s));
  // Fig. 6.14: wall <-> corner, never wall <-> wall (orientation sets 90 deg apart).
  for (std::size_t i = 1; i <= 4; ++i) {
    EXPECT_TRUE(graph.hasEdge(s, i));
    for (std::size_t j = 1; j <= 4; ++j) EXPECT_FALSE(graph.hasEdge(i, j)) << i << " " << j;
  }
  int wall_corner = 0;
  for (std::size_t i = 1; i <= 4; ++i)
    for (std::size_t j = 5; j <= 8; ++j) wall_corner += graph.hasEdge(i, j) ? 1 : 0;
  EXPECT_EQ(wall_corner, 8);  // each corner meets its two walls
  // The pile in the (-x, -y) corner touches the -x and -y walls and that corner only.
  int pile_walls = 0, pile_corners = 0;
  for (std::size_t i = 1; i <= 4; ++i) pile_walls += graph.hasEdge(pl, i) ? 1 : 0;
  for (std::size_t i = 5; i <= 8; ++i) pile_corners += graph.hasEdge(pl, i) ? 1 : 0;
  EXPECT_EQ(pile_walls, 2);
  EXPECT_EQ(pile_corners, 1);
  // Frames: z along the EC normal.
  EXPECT_TRUE(graph.nodes[1].X_WN.linear().col(2).isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_NEAR(graph.nodes[1].X_WN.linear().determinant(), 1.0, 1e-12);
  EXPECT_EQ(graph.nodes[1].corner_angle_deg, 180.0);
  // The wall at x = +0.3 faces -x: the hand heads +x into it, yaw 0 deg +- 30.
  EXPECT_EQ(graph.nodes[1].orientations_deg, (std::vector<int>{0, 15, 30, 330, 345}));

  const nlohmann::json j = nlohmann::json::parse(toJson(graph));
  ASSERT_EQ(j["nodes"].size(), 10u);
  EXPECT_EQ(j["nodes"][0]["kind"], "surface");
  EXPECT_EQ(j["nodes"][1]["kind"], "wall");
  EXPECT_EQ(j["nodes"][5]["kind"], "corner");
  EXPECT_EQ(j["nodes"][9]["kind"], "pile");
  EXPECT_EQ(j["nodes"][9]["pile_cardinality"], 7);
  EXPECT_EQ(j["edges"].size(), graph.edges.size());
}

}  // namespace
}  // namespace ece::perception
