#include "common/render/depth_camera.hpp"
#include "common/render/ground_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ece::render {
namespace {

const std::string kScenes = std::string(ECE_SOURCE_DIR) + "/common/render/scenes/";

Scene flatGround(double height) {
  Scene s;
  s.ground_z = 0.0;
  s.camera.intrinsics = {64, 48, 50, 50, 31.5, 23.5};
  s.camera.X_WC = lookAt({0, 0, height}, {0, 0, 0});
  return s;
}

TEST(Render, LookAtIsAnOpticalFrame) {
  const Eigen::Isometry3d X = lookAt({0, 0, 1}, {1, 0, 1});
  EXPECT_TRUE(X.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(X.linear().col(0).isApprox(-Eigen::Vector3d::UnitY()));  // image right
  EXPECT_TRUE(X.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ()));  // image down
  const Eigen::Isometry3d down = lookAt({0, 0, 1}, {0, 0, 0});
  EXPECT_NEAR(down.linear().determinant(), 1.0, 1e-12);
}

TEST(Render, GroundPlaneDepthIsExact) {
  const Scene s = flatGround(1.25);
  const DepthImage d = renderDepth(s.camera, s, s.noise);
  ASSERT_EQ(d.depth_m.size(), 64u * 48u);
  for (float z : d.depth_m) EXPECT_NEAR(z, 1.25, 1e-6);
  const ece::PointCloud c = toPointCloud(d, s.camera);
  EXPECT_EQ(c.width, 64u);
  EXPECT_EQ(c.height, 48u);
  // Back to world: every point on z = 0.
  for (const auto& p : c.points) EXPECT_NEAR((s.camera.X_WC * p.cast<double>()).z(), 0.0, 1e-5);
}

TEST(Render, NoiseAndDropoutFollowTheModel) {
  Scene s = flatGround(1.0);
  s.camera.intrinsics = {320, 240, 250, 250, 159.5, 119.5};
  const NoiseModel noise{0.002, 0.0, 0.1, 5};
  const DepthImage d = renderDepth(s.camera, s, noise);
  double sum = 0, sum2 = 0;
  std::size_t n = 0, dropped = 0;
  for (float z : d.depth_m) {
    if (std::isnan(z)) {
      ++dropped;
      continue;
    }
    sum += z;
    sum2 += double(z) * z;
    ++n;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 2e-4);
  EXPECT_NEAR(sd, 0.002, 2e-4);
  EXPECT_NEAR(double(dropped) / d.depth_m.size(), 0.1, 0.01);
  // Seeded: the same seed gives the same image, another seed another one.
  auto same = [](const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
    return true;
  };
  EXPECT_TRUE(same(renderDepth(s.camera, s, noise).depth_m, d.depth_m));
  NoiseModel other = noise;
  other.seed = 6;
  EXPECT_FALSE(same(renderDepth(s.camera, s, other).depth_m, d.depth_m));
}

TEST(Render, PrimitivesHitAtTheRightDepth) {
  Scene s = flatGround(1.0);
  s.camera.intrinsics = {65, 65, 100, 100, 32, 32};
  Object ball;
  ball.type = ObjectType::kTennisBall;
  ball.X_WO.translation() = Eigen::Vector3d(0, 0, 0.027);
  s.objects.push_back(ball);
  DepthImage d = renderDepth(s.camera, s, s.noise);
  EXPECT_NEAR(d.at(32, 32), 1.0 - 0.054, 1e-6);
  s.objects[0].type = ObjectType::kCylinder;
  s.objects[0].X_WO.translation().z() = 0.025;
  d = renderDepth(s.camera, s, s.noise);
  EXPECT_NEAR(d.at(32, 32), 1.0 - 0.05, 1e-6);
  s.objects[0].type = ObjectType::kCube;
  s.objects[0].X_WO.translation().z() = 0.0225;
  d = renderDepth(s.camera, s, s.noise);
  EXPECT_NEAR(d.at(32, 32), 1.0 - 0.045, 1e-6);
  EXPECT_NEAR(d.at(0, 0), 1.0, 1e-6);  // corner ray passes the cube and hits the ground
}

TEST(Render, DefaultBinSceneFileMatchesBuiltIn) {
  const Scene f = loadSceneFile(kScenes + "default_bin.yaml").value();
  const Scene b = defaultBinScene();
  ASSERT_EQ(f.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < f.objects.size(); ++i) {
    double nearest = 1e9;  // same set of balls, order may differ
    for (const Object& o : b.objects)
      nearest = std::min(nearest, (f.objects[i].X_WO.translation() - o.X_WO.translation()).norm());
    EXPECT_LT(nearest, 1e-3) << i;
  }
  EXPECT_TRUE(f.camera.X_WC.isApprox(b.camera.X_WC, 1e-9));
  const GroundTruth gt = groundTruth(f);
  EXPECT_EQ(gt.support.source, "bin:bin");
  EXPECT_NEAR(gt.support.height(), 0.01, 1e-12);
  EXPECT_EQ(gt.walls.size(), 4u);
  EXPECT_EQ(gt.corners.size(), 4u);
  EXPECT_TRUE(gt.edges.empty());
  ASSERT_EQ(gt.piles.size(), 1u);
  EXPECT_EQ(gt.piles[0].count, 7);
  EXPECT_NEAR(gt.piles[0].top_z, 0.0645, 1e-9);
  for (const WallTruth& w : gt.walls) {
    // Inward: the bin centre is on the positive side of every wall plane.
    EXPECT_GT(w.inward_normal.dot(gt.support.X_WS.translation()) - w.offset, 0.19) << w.name;
  }
  // The centre pixel sees the floor or a ball, never the ground outside the bin.
  const DepthImage d = renderDepth(f.camera, f, NoiseModel{});
  const Eigen::Vector3d p = f.camera.X_WC * toPointCloud(d, f.camera).at(320, 240).cast<double>();
  EXPECT_GT(p.z(), 0.009);
}

TEST(Render, TableSceneGroundTruth) {
  const Scene s = loadSceneFile(kScenes + "table_wall.yaml").value();
  const GroundTruth gt = groundTruth(s);
  EXPECT_EQ(gt.support.source, "table:table");
  ASSERT_EQ(gt.walls.size(), 1u);
  EXPECT_TRUE(gt.walls[0].inward_normal.isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(gt.walls[0].offset, -0.30, 1e-9);
  EXPECT_EQ(gt.edges.size(), 3u);
  EXPECT_TRUE(gt.corners.empty());
  ASSERT_EQ(gt.piles.size(), 2u);
  EXPECT_EQ(gt.piles[0].count, 1);
  EXPECT_EQ(gt.piles[1].count, 5);
  EXPECT_EQ(gt.piles[1].type, ObjectType::kCube);
}

TEST(Render, SceneErrorsNameTheField) {
  auto msg = [](const std::string& y) {
    auto s = parseScene(y);
    return s ? std::string("no error") : s.error();
  };
  EXPECT_EQ(msg("objects: [{type: banana}]"), "objects[0].type: 'banana' is not one of " + objectTypeNames());
  EXPECT_EQ(msg("bins: [{inner_size: [1]}]"), "bins[0].inner_size: expected 2 numbers, got 1");
  EXPECT_EQ(msg("tables: [{thickness: -1}]"), "tables[0].thickness: must be > 0");
  EXPECT_EQ(msg("noise: {dropout: 2}"), "noise.dropout: must be in [0, 1]");
  EXPECT_EQ(msg("camera: {look_at: {eye: [0,0,1], target: [0,0,1]}}"), "camera.look_at: eye == target");
  EXPECT_EQ(msg("walls: [{pose: {xyz: [0, a, 0]}}]"), "walls[0].pose.xyz[1]: expected a number, got 'a'");
  EXPECT_NE(loadSceneFile("/nonexistent.yaml").error().find("/nonexistent.yaml: cannot read"), std::string::npos);
}

TEST(Render, YamlRoundTripAndRandomScenesAreDeterministic) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const Scene a = randomScene(seed);
    const Scene b = parseScene(toYaml(a)).value();
    EXPECT_TRUE(a.camera.X_WC.isApprox(b.camera.X_WC, 1e-6));
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (std::size_t i = 0; i < a.objects.size(); ++i) EXPECT_TRUE(a.objects[i].X_WO.isApprox(b.objects[i].X_WO, 1e-6));
    EXPECT_EQ(a.bins.size() + a.tables.size(), 1u);
    EXPECT_FALSE(a.objects.empty());
    const Scene c = randomScene(seed);
    EXPECT_EQ(toYaml(a), toYaml(c));
  }
}

TEST(Render, CatalogMatchesTable61) {
  EXPECT_DOUBLE_EQ(objectSpec(ObjectType::kTennisBall).radius_m, 0.027);
  EXPECT_DOUBLE_EQ(objectSpec(ObjectType::kCylinder).half_height_m, 0.025);
  EXPECT_DOUBLE_EQ(objectSpec(ObjectType::kCube).radius_m * 2, 0.045);
  EXPECT_EQ(objectTypeFromString("lime_net_bag"), ObjectType::kLime);
  EXPECT_FALSE(objectTypeFromString("pear").has_value());
  EXPECT_NEAR(objectSpec(ObjectType::kCube).volume_m3(), 0.045 * 0.045 * 0.045, 1e-12);
}

}  // namespace
}  // namespace ece::render
