// ece_foxglove_views: what Foxglove's 3D panel would draw -- the graph's hand regions where the
// graph puts them, normals along the EC normal, one line per edge with its label; a cloud's
// finite points byte for byte; particles coloured by group; robot link frames that compose to
// the model's forward kinematics.
#include "common/foxglove/views.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

namespace fox = ece::foxglove;

namespace {

ece::EceGraph twoNodeGraph() {
  ece::EceGraph g;
  g.frame_id = "world";
  g.stamp_ns = 1'500'000'000;
  ece::EceNode surface;
  surface.id = "surface_0";
  surface.kind = ece::EcKind::kSurface;
  surface.hand_region.X_WB.translation() = Eigen::Vector3d(0.5, 0.0, 0.1);
  surface.hand_region.half_extents_m = Eigen::Vector3d(0.3, 0.2, 0.05);
  ece::EceNode wall;
  wall.id = "wall_0";
  wall.kind = ece::EcKind::kWall;
  // Wall normal along -x (into the bin): z of X_WN is -x.
  wall.X_WN.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  wall.X_WN.translation() = Eigen::Vector3d(0.8, 0.0, 0.1);
  wall.hand_region.X_WB.translation() = Eigen::Vector3d(0.75, 0.0, 0.1);
  wall.hand_region.half_extents_m = Eigen::Vector3d(0.05, 0.2, 0.05);
  g.nodes = {surface, wall};
  g.edges = {{0, 1}};
  return g;
}

Eigen::Vector3d xAxis(const foxglove::Pose& p) {
  const Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z());
  return q * Eigen::Vector3d::UnitX();
}

TEST(FoxgloveViews, GraphSceneDrawsRegionsNormalsAndLabelledEdges) {
  const auto g = twoNodeGraph();
  const auto s = fox::graphScene(g);
  ASSERT_EQ(s.entities_size(), 1);
  const auto& e = s.entities(0);
  EXPECT_EQ(e.frame_id(), "world");
  EXPECT_EQ(e.timestamp().seconds(), 1);
  EXPECT_EQ(e.timestamp().nanos(), 500'000'000);
  ASSERT_EQ(e.cubes_size(), 2);
  EXPECT_DOUBLE_EQ(e.cubes(0).pose().position().x(), 0.5);
  EXPECT_DOUBLE_EQ(e.cubes(0).size().x(), 0.6);  // full side = 2 x half extent
  EXPECT_DOUBLE_EQ(e.cubes(1).size().x(), 0.1);
  EXPECT_NE(e.cubes(0).color().b(), e.cubes(1).color().b());  // surface and wall differ
  ASSERT_EQ(e.arrows_size(), 2);
  EXPECT_TRUE(xAxis(e.arrows(0).pose()).isApprox(Eigen::Vector3d::UnitZ(), 1e-9));    // surface: up
  EXPECT_TRUE(xAxis(e.arrows(1).pose()).isApprox(-Eigen::Vector3d::UnitX(), 1e-9));  // wall: into the bin
  ASSERT_EQ(e.lines_size(), 1);
  EXPECT_EQ(e.lines(0).type(), foxglove::LinePrimitive::LINE_LIST);
  ASSERT_EQ(e.lines(0).points_size(), 2);
  EXPECT_DOUBLE_EQ(e.lines(0).points(1).x(), 0.75);
  std::vector<std::string> texts;
  for (const auto& t : e.texts()) texts.push_back(t.text());
  EXPECT_EQ(texts, (std::vector<std::string>{"surface_0 (surface)", "wall_0 (wall)", "surface_0 -> wall_0"}));
  // Round trip through the wire format Foxglove reads.
  foxglove::SceneUpdate back;
  ASSERT_TRUE(back.ParseFromString(s.SerializeAsString()));
  EXPECT_EQ(back.entities(0).texts_size(), 3);
}

TEST(FoxgloveViews, AnEdgeToAMissingNodeIsRefusedNamingIt) {
  auto g = twoNodeGraph();
  g.edges.push_back({1, 7});
  try {
    fox::graphScene(g);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("edge 1 -> 7"), std::string::npos) << e.what();
  }
}

TEST(FoxgloveViews, CloudPacksTheFinitePointsAsFloat32) {
  ece::PointCloud pc;
  pc.frame_id = "camera";
  pc.width = 3;
  pc.height = 1;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pc.points = {{1.f, 2.f, 3.f}, {nan, 0.f, 0.f}, {-4.f, 5.5f, 6.f}};
  const auto c = fox::cloud(pc);
  EXPECT_EQ(c.frame_id(), "camera");
  EXPECT_EQ(c.point_stride(), 12u);
  ASSERT_EQ(c.fields_size(), 3);
  EXPECT_EQ(c.fields(2).name(), "z");
  EXPECT_EQ(c.fields(2).offset(), 8u);
  EXPECT_EQ(c.fields(2).type(), foxglove::PackedElementField::FLOAT32);
  ASSERT_EQ(c.data().size(), 24u);  // the NaN point is left out
  float p[6];
  std::memcpy(p, c.data().data(), 24);
  EXPECT_EQ(p[0], 1.f);
  EXPECT_EQ(p[3], -4.f);
  EXPECT_EQ(p[4], 5.5f);
  EXPECT_DOUBLE_EQ(c.pose().orientation().w(), 1.0);
}

TEST(FoxgloveViews, ParticlesAreColouredByGroup) {
  const std::vector<Eigen::Vector3d> pts{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const auto c = fox::groupedPoints(pts, {0, 0, 1}, "world", 0);
  EXPECT_EQ(c.point_stride(), 16u);
  ASSERT_EQ(c.data().size(), 48u);
  const auto rgb = [&](int i) { return c.data().substr(static_cast<std::size_t>(16 * i + 12), 3); };
  EXPECT_EQ(rgb(0), rgb(1));
  EXPECT_NE(rgb(0), rgb(2));
  EXPECT_EQ(static_cast<unsigned char>(c.data()[15]), 255);  // opaque
  EXPECT_THROW(fox::groupedPoints(pts, {0}, "world", 0), std::invalid_argument);
}

TEST(FoxgloveViews, RobotFramesComposeToTheForwardKinematics) {
  const auto model = ece::robot::RobotModel::fromUrdfFile(std::string(ECE_SHARED_DIR) + "/data/robots/panda/panda_arm.urdf");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
  for (int i = 0; i < q.size(); ++i) q[i] = 0.1 * (i + 1);
  q = q.cwiseMax(model.lowerLimits()).cwiseMin(model.upperLimits());
  const auto t = fox::robotTransforms(model, q, 42, "world");
  const auto X_WL = model.forwardKinematics(q);
  // Compose parent -> child from the world down and compare with the model's X_WL.
  std::map<std::string, Eigen::Isometry3d> X_W;
  X_W["world"] = Eigen::Isometry3d::Identity();
  for (int pass = 0; pass < t.transforms_size(); ++pass)
    for (const auto& f : t.transforms()) {
      if (!X_W.count(f.parent_frame_id()) || X_W.count(f.child_frame_id())) continue;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = Eigen::Vector3d(f.translation().x(), f.translation().y(), f.translation().z());
      X.linear() =
          Eigen::Quaterniond(f.rotation().w(), f.rotation().x(), f.rotation().y(), f.rotation().z()).toRotationMatrix();
      X_W[f.child_frame_id()] = X_W[f.parent_frame_id()] * X;
    }
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const std::string& name = model.links()[l].name;
    ASSERT_TRUE(X_W.count(name)) << name << " has no chain of frames to world";
    EXPECT_TRUE(X_W[name].isApprox(X_WL[l], 1e-9)) << name;
  }
  EXPECT_EQ(t.transforms(0).timestamp().nanos(), 42);
}

}  // namespace
