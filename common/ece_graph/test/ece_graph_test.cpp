#include "common/ece_graph/ece_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ece {
namespace {

OrientedBox box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw_rad = 0.0) {
  OrientedBox b;
  b.X_WB.translation() = centre;
  b.X_WB.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.half_extents_m = half;
  return b;
}

EceNode node(const std::string& id, EcKind kind, const OrientedBox& region, std::vector<int> r = {0, 90, 180, 270}) {
  EceNode n;
  n.id = id;
  n.kind = kind;
  n.hand_region = region;
  n.orientations_deg = std::move(r);
  if (kind == EcKind::kPile) {
    n.pile_cardinality = 5;
    n.object_type = "tennis_ball_60g";
  }
  return n;
}

TEST(EcKind, NamesRoundTrip) {
  for (EcKind k : {EcKind::kSurface, EcKind::kWall, EcKind::kCorner, EcKind::kEdge, EcKind::kPile, EcKind::kObject}) {
    const auto back = ecKindFromString(toString(k));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, k);
  }
  EXPECT_STREQ(toString(EcKind::kCorner), "corner");
  EXPECT_FALSE(ecKindFromString("Wall").has_value());  // names are lower case
  EXPECT_FALSE(ecKindFromString("").has_value());
}

TEST(Intersects, AxisAlignedOverlapGapAndTouch) {
  const Eigen::Vector3d h(0.5, 0.5, 0.5);
  EXPECT_TRUE(intersects(box({0, 0, 0}, h), box({0.9, 0, 0}, h)));
  EXPECT_FALSE(intersects(box({0, 0, 0}, h), box({1.01, 0, 0}, h)));
  EXPECT_TRUE(intersects(box({0, 0, 0}, h), box({1.0, 0, 0}, h)));  // touching faces
  EXPECT_FALSE(intersects(box({0, 0, 0}, h), box({0, 0, -1.2}, h)));
}

TEST(Intersects, RotatedBoxesNeedTheFullTest) {
  const Eigen::Vector3d h(0.5, 0.5, 0.5);
  // A cube rotated 45 deg reaches sqrt(0.5) ~ 0.707 along x.
  EXPECT_TRUE(intersects(box({0, 0, 0}, h), box({1.15, 0, 0}, h, M_PI / 4)));
  EXPECT_FALSE(intersects(box({0, 0, 0}, h), box({1.25, 0, 0}, h, M_PI / 4)));
  // Diagonal placement: the face axes of a overlap but b's face axis separates.
  EXPECT_FALSE(intersects(box({0, 0, 0}, h), box({0.95, 0.95, 0}, h, M_PI / 4)));
}

TEST(Intersects, EdgeEdgeAxisSeparates) {
  // Two unit cubes, one rotated 45 deg about y (an edge along y points at +x), the other
  // 45 deg about z (an edge along z points at -x). Along x each reaches sqrt(2)/2, so at a
  // centre distance of 1.5 only the edge-cross-product axis y x z = x separates them; every
  // face axis still overlaps (worked out by hand: face-axis separation needs d > 1.91).
  const Eigen::Vector3d h(0.5, 0.5, 0.5);
  OrientedBox a;
  a.X_WB.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  a.half_extents_m = h;
  OrientedBox b;
  b.X_WB.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.half_extents_m = h;
  b.X_WB.translation() = Eigen::Vector3d(1.5, 0, 0);
  EXPECT_FALSE(intersects(a, b));
  EXPECT_FALSE(intersects(b, a));
  b.X_WB.translation() = Eigen::Vector3d(1.3, 0, 0);
  EXPECT_TRUE(intersects(a, b));
}

TEST(Intersects, NonFiniteNeverIntersects) {
  OrientedBox a = box({0, 0, 0}, {1, 1, 1});
  OrientedBox b = a;
  b.X_WB.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(intersects(a, b));
}

TEST(BuildEdges, Eq62NeedsBoxAndOrientationOverlap) {
  EceGraph g;
  g.nodes.push_back(node("surface", EcKind::kSurface, box({0, 0, 0}, {0.3, 0.3, 0.02})));
  g.nodes.push_back(node("wall", EcKind::kWall, box({0.35, 0, 0.1}, {0.02, 0.3, 0.1})));
  g.nodes.push_back(node("far", EcKind::kWall, box({2.0, 0, 0.1}, {0.02, 0.3, 0.1})));
  g.nodes.push_back(node("rot", EcKind::kWall, box({-0.35, 0, 0.1}, {0.02, 0.3, 0.1}), {45}));
  buildEdges(g, HandParams{});
  EXPECT_TRUE(g.hasEdge(0, 1));
  EXPECT_TRUE(g.hasEdge(1, 0));
  EXPECT_FALSE(g.hasEdge(0, 2));  // too far
  EXPECT_FALSE(g.hasEdge(0, 3));  // boxes overlap, but no common orientation
  EXPECT_FALSE(g.hasEdge(0, 0));
  EXPECT_EQ(g.edges.size(), 2u);
  EXPECT_TRUE(validate(g)) << validate(g).error();
}

TEST(BuildEdges, HandWidthDecidesConnectivity) {
  EceGraph g;
  // 0.06 m gap between the regions.
  g.nodes.push_back(node("a", EcKind::kSurface, box({0, 0, 0}, {0.1, 0.1, 0.1})));
  g.nodes.push_back(node("b", EcKind::kWall, box({0.26, 0, 0}, {0.1, 0.1, 0.1})));
  HandParams narrow;
  narrow.hand_width_m = 0.02;  // inflates each box by 0.01: gap stays
  buildEdges(g, narrow);
  EXPECT_TRUE(g.edges.empty());
  HandParams wide;
  wide.hand_width_m = 0.10;  // inflates each box by 0.05: gap closes
  buildEdges(g, wide);
  EXPECT_EQ(g.edges.size(), 2u);
  // buildEdges replaces, never appends.
  buildEdges(g, wide);
  EXPECT_EQ(g.edges.size(), 2u);
}

TEST(Graph, FindAndHasEdge) {
  EceGraph g;
  g.nodes.push_back(node("a", EcKind::kSurface, box({0, 0, 0}, {1, 1, 1})));
  g.nodes.push_back(node("b", EcKind::kWall, box({0, 0, 0}, {1, 1, 1})));
  g.edges.push_back({0, 1});
  EXPECT_EQ(g.find("b"), std::optional<std::size_t>(1));
  EXPECT_FALSE(g.find("c").has_value());
  EXPECT_TRUE(g.hasEdge(0, 1));
  EXPECT_FALSE(g.hasEdge(1, 0));
}

class Validate : public ::testing::Test {
 protected:
  void SetUp() override {
    g.nodes.push_back(node("surface", EcKind::kSurface, box({0, 0, 0}, {0.3, 0.3, 0.02})));
    g.nodes.push_back(node("pile", EcKind::kPile, box({0, 0, 0.05}, {0.1, 0.1, 0.05})));
    g.nodes.push_back(node("corner", EcKind::kCorner, box({0.3, 0.3, 0.1}, {0.05, 0.05, 0.1})));
    g.nodes[2].corner_angle_deg = 90.0;
    g.edges.push_back({0, 1});
    ASSERT_TRUE(validate(g)) << validate(g).error();
  }
  EceGraph g;
};

TEST_F(Validate, MissingNodeNamesEdgeAndCount) {
  g.edges.push_back({0, 9});
  EXPECT_EQ(validate(g).error(), "edges[1].to = 9 refers to a missing node (graph has 3 nodes)");
}

TEST_F(Validate, SelfLoop) {
  g.edges.push_back({1, 1});
  EXPECT_NE(validate(g).error().find("edges[1] is a self-loop"), std::string::npos);
}

TEST_F(Validate, DuplicateEdgeNamesBothCopiesAndTheNodes) {
  g.edges.push_back({1, 0});  // the reverse direction is another edge
  g.edges.push_back({0, 2});
  ASSERT_TRUE(validate(g)) << validate(g).error();
  g.edges.push_back({0, 1});
  EXPECT_EQ(validate(g).error(), "edges[3] duplicates edges[0] (surface -> pile)");
}

TEST_F(Validate, NanFrame) {
  g.nodes[1].X_WN.translation().y() = std::nan("");
  EXPECT_EQ(validate(g).error(), "nodes[1].X_WN is not finite");
}

TEST_F(Validate, NonRigidFrame) {
  g.nodes[0].hand_region.X_WB.linear() *= 2.0;
  EXPECT_EQ(validate(g).error(), "nodes[0].hand_region.X_WB rotation is not orthonormal");
}

TEST_F(Validate, DuplicateAndEmptyIds) {
  g.nodes[2].id = "surface";
  EXPECT_EQ(validate(g).error(), "nodes[2].id \"surface\" duplicates nodes[0].id");
  g.nodes[2].id = "";
  EXPECT_EQ(validate(g).error(), "nodes[2].id is empty");
}

TEST_F(Validate, OrientationsRangeAndOrder) {
  g.nodes[0].orientations_deg = {0, 360};
  EXPECT_EQ(validate(g).error(), "nodes[0].orientations_deg[1] = 360 is outside [0, 360)");
  g.nodes[0].orientations_deg = {90, 0};
  EXPECT_EQ(validate(g).error(), "nodes[0].orientations_deg is not sorted and unique");
}

TEST_F(Validate, PileFields) {
  g.nodes[1].pile_cardinality = 0;
  EXPECT_EQ(validate(g).error(), "nodes[1].pile_cardinality must be >= 1 for a pile");
  g.nodes[1].pile_cardinality = 3;
  g.nodes[1].object_type.clear();
  EXPECT_EQ(validate(g).error(), "nodes[1].object_type is empty for a pile");
}

TEST_F(Validate, CornerAngleAndExtentAndHalfExtents) {
  g.nodes[2].corner_angle_deg = 0.0;
  EXPECT_EQ(validate(g).error(), "nodes[2].corner_angle_deg must be in (0, 360) for a corner");
  g.nodes[2].corner_angle_deg = 90.0;
  g.nodes[0].extent_m = -1.0;
  EXPECT_EQ(validate(g).error(), "nodes[0].extent_m must be finite and >= 0 for a surface");
  g.nodes[0].extent_m = 0.5;
  g.nodes[0].height_m = std::nan("");  // a surface has no height
  EXPECT_TRUE(validate(g)) << validate(g).error();
  g.nodes[0].hand_region.half_extents_m.z() = -0.1;
  EXPECT_EQ(validate(g).error(), "nodes[0].hand_region.half_extents_m has a negative component");
}

TEST_F(Validate, WallHeight) {
  g.nodes.push_back(node("wall", EcKind::kWall, box({0.3, 0, 0.1}, {0.02, 0.3, 0.1})));
  g.nodes.back().height_m = 0.18;
  EXPECT_TRUE(validate(g)) << validate(g).error();
  g.nodes.back().height_m = -0.01;
  EXPECT_EQ(validate(g).error(), "nodes[3].height_m must be finite and >= 0 for a wall");
  g.nodes.back().height_m = std::nan("");
  EXPECT_EQ(validate(g).error(), "nodes[3].height_m must be finite and >= 0 for a wall");
  g.nodes.back().height_m = 0.18;
  g.nodes.back().support_angle_deg = 92.5;  // measured, leaning back a little
  EXPECT_TRUE(validate(g)) << validate(g).error();
  g.nodes.back().support_angle_deg = 180.0;
  EXPECT_EQ(validate(g).error(), "nodes[3].support_angle_deg must be in [0, 180) for a wall (0 = unknown)");
}

TEST_F(Validate, NotApplicablePropertiesMayBeNan) {
  g.nodes[0].corner_angle_deg = std::nan("");  // a surface has no corner angle
  g.nodes[1].extent_m = std::nan("");          // a pile has no extent
  EXPECT_TRUE(validate(g)) << validate(g).error();
  g.nodes[2].corner_angle_deg = std::nan("");
  EXPECT_EQ(validate(g).error(), "nodes[2].corner_angle_deg must be in (0, 360) for a corner");
}

TEST_F(Validate, UnknownKind) {
  g.nodes[0].kind = static_cast<EcKind>(17);
  EXPECT_EQ(validate(g).error(), "nodes[0].kind = 17 is not a known EC kind");
}

}  // namespace
}  // namespace ece
