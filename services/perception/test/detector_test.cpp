#include "services/perception/detector.hpp"
#include "common/render/depth_camera.hpp"
#include "services/perception/test/scene_truth.hpp"

#include <gtest/gtest.h>

#include <tuple>

#include <cmath>
#include <limits>

namespace ece::perception {
namespace {

using test::angleDeg;
const std::string kScenes = std::string(ECE_SOURCE_DIR) + "/common/render/scenes/";
const std::string kConfig = std::string(ECE_SOURCE_DIR) + "/services/perception/config/perception.yaml";

int count(const ece::EceGraph& g, ece::EcKind k) {
  int n = 0;
  for (const auto& node : g.nodes) n += node.kind == k ? 1 : 0;
  return n;
}

TEST(Detector, ShippedConfigLoadsAndMatchesTheDefaults) {
  const DetectorConfig c = loadDetectorConfig(kConfig);
  const DetectorConfig d;
  EXPECT_EQ(c.organized_stride, d.organized_stride);
  EXPECT_EQ(c.plane_distance_m, d.plane_distance_m);
  EXPECT_EQ(c.max_horizontal_planes, d.max_horizontal_planes);
  EXPECT_EQ(c.wall_clearance_m, d.wall_clearance_m);
  EXPECT_EQ(c.graph.hand.hand_width_m, d.graph.hand.hand_width_m);
  EXPECT_EQ(c.known_bin.inner_length_m, d.known_bin.inner_length_m);
  EXPECT_EQ(c.min_wall_points, d.min_wall_points);
  ASSERT_EQ(c.frames.count("camera_depth_optical_frame"), 1u);
  EXPECT_TRUE(c.frames.at("camera_depth_optical_frame").isApprox(ece::render::defaultBinScene().camera.X_WC, 1e-9));
}

TEST(Detector, ConfigErrorsNameTheKey) {
  auto msg = [](const std::string& y) {
    try {
      parseDetectorConfig(y);
    } catch (const ece::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(msg("planes: {distance_m: -1}"), "planes.distance_m: must be > 0");
  EXPECT_EQ(msg("planes: {distance_m: abc}"), "planes.distance_m: expected a number, got 'abc'");
  EXPECT_EQ(msg("planes: {min_wall_points: -3}"), "planes.min_wall_points: must be >= 0");
  EXPECT_EQ(msg("planes: 5"), "planes: expected a map");
  EXPECT_EQ(msg("gravity: sideways"), "gravity: 'sideways' is not 'frame' or 'scene'");
  EXPECT_EQ(msg("graph: {orientation_step_deg: 7}"), "graph.orientation_step_deg: must divide 360");
  EXPECT_EQ(msg("frames: {cam: {xyz: [1, 2]}}"), "frames.cam.xyz: expected 3 numbers, got 2");
  EXPECT_EQ(msg("known_bin: {inner_size: [0.3, 0.5]}"), "known_bin.inner_size: need length >= width > 0");
  EXPECT_THROW(loadDetectorConfig("/nonexistent.yaml"), ece::Error);
  DetectorConfig bad;
  bad.object_type = "banana";
  EXPECT_THROW(Detector{bad}, ece::Error);
}

TEST(Detector, BadInputGivesAClearErrorAndNoGraph) {
  const Detector det(DetectorConfig{});
  ece::PointCloud empty;
  empty.frame_id = "world";
  Detection r = det.detect(empty);
  EXPECT_EQ(r.error, DetectError::kEmptyCloud);
  EXPECT_EQ(r.reason, "empty cloud");
  EXPECT_FALSE(r.graph);

  ece::PointCloud nan;
  nan.frame_id = "world";
  nan.width = 4;
  nan.height = 2;
  nan.points.assign(8, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  r = det.detect(nan);
  EXPECT_EQ(r.error, DetectError::kEmptyCloud);
  EXPECT_EQ(r.reason, "cloud has no finite point");

  ece::PointCloud wrong = nan;
  wrong.points.resize(5, Eigen::Vector3f::Zero());
  r = det.detect(wrong);
  EXPECT_EQ(r.error, DetectError::kEmptyCloud);
  EXPECT_EQ(r.reason, "cloud has 5 points but width * height = 8");

  ece::PointCloud unknown = ece::render::renderCloud(ece::render::defaultBinScene());
  unknown.frame_id = "lidar_link";
  r = det.detect(unknown);
  EXPECT_EQ(r.error, DetectError::kUnknownFrame);
  EXPECT_NE(r.reason.find("unknown frame_id 'lidar_link'"), std::string::npos) << r.reason;
}

TEST(Detector, NoSupportSurface) {
  // A vertical wall only, seen head-on.
  ece::render::Scene s;
  ece::render::Wall w;
  w.length = 2;
  w.height = 2;
  s.walls.push_back(w);
  s.camera.X_WC = ece::render::lookAt({0, -1, 1}, {0, 0, 1});
  const Detection r = Detector(DetectorConfig{}).detect(ece::render::renderCloud(s), s.camera.X_WC);
  EXPECT_EQ(r.error, DetectError::kNoSupportSurface);
  EXPECT_NE(r.reason.find("no support surface"), std::string::npos) << r.reason;
}

TEST(Detector, EmptyBinHasAGraphButNoObject) {
  ece::render::Scene s = ece::render::defaultBinScene();
  s.objects.clear();
  const Detection r = Detector(DetectorConfig{}).detect(ece::render::renderCloud(s), s.camera.X_WC);
  EXPECT_EQ(r.error, DetectError::kNoObject) << r.reason;
  ASSERT_TRUE(r.graph);
  EXPECT_EQ(count(*r.graph, ece::EcKind::kWall), 4);
  EXPECT_EQ(count(*r.graph, ece::EcKind::kPile) + count(*r.graph, ece::EcKind::kObject), 0);
}

// The embedded demo through the wire format: encode -> decode -> detect by frame_id.
TEST(Detector, DefaultBinSceneThroughPointCloud2) {
  const ece::render::Scene s = ece::render::defaultBinScene();
  const ece::PointCloud2Layout msg = ece::encodePointCloud2(ece::render::renderCloud(s));
  const auto in = ece::decodePointCloud2(msg);
  ASSERT_TRUE(in) << in.error();
  DetectorConfig cfg = loadDetectorConfig(kConfig);
  cfg.object_type = "tennis_ball_60g";  // the bin's good
  const Detector det(cfg);
  const Detection r = det.detect(*in);
  ASSERT_TRUE(r.ok()) << r.reason;
  const ece::EceGraph& g = *r.graph;
  EXPECT_TRUE(ece::validate(g)) << ece::validate(g).error();
  EXPECT_EQ(g.frame_id, "world");
  EXPECT_EQ(g.stamp_ns, in->stamp_ns);
  EXPECT_EQ(count(g, ece::EcKind::kSurface), 1);
  EXPECT_EQ(count(g, ece::EcKind::kWall), 4);
  EXPECT_EQ(count(g, ece::EcKind::kCorner), 4);
  EXPECT_EQ(count(g, ece::EcKind::kEdge), 0);
  // The wall tops the arm must clear: 0.18 m bin walls above the floor.
  for (const ece::EceNode& n : g.nodes) {
    if (n.kind == ece::EcKind::kWall) {
      EXPECT_NEAR(n.height_m, 0.18, 0.01) << n.id;
    }
  }
  ASSERT_EQ(count(g, ece::EcKind::kPile), 1);
  const ece::EceNode& pile = g.nodes[*g.find("pile_0")];
  EXPECT_NEAR(pile.pile_cardinality, 7, 2);  // height-map estimate of 7 tennis balls
  EXPECT_EQ(pile.object_type, "tennis_ball_60g");
  const ece::render::GroundTruth gt = ece::render::groundTruth(s);
  const SceneGeometry truth = test::truthGeometry(gt);
  EXPECT_LT((pile.hand_region.X_WB.translation() - truth.clusters[0].box.X_WB.translation()).norm(), 0.01);
  EXPECT_LT(angleDeg(r.geometry.support.normal(), Eigen::Vector3d::UnitZ()), 1.0);
  for (const auto& c : r.geometry.corners) EXPECT_NEAR(c.angle_deg, 90, 2);
  // Fig. 6.14: the pile in the corner connects to the surface, its two walls and the corner.
  const std::size_t p = *g.find("pile_0");
  int walls = 0, corners = 0;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    if (!g.hasEdge(p, i)) continue;
    walls += g.nodes[i].kind == ece::EcKind::kWall ? 1 : 0;
    corners += g.nodes[i].kind == ece::EcKind::kCorner ? 1 : 0;
  }
  EXPECT_TRUE(g.hasEdge(p, *g.find("surface")));
  EXPECT_EQ(walls, 2);
  EXPECT_EQ(corners, 1);
  // The order can fix the cardinality.
  DetectOptions opt;
  opt.pile_cardinality = 12;
  EXPECT_EQ(det.detect(*in, opt).graph->nodes[p].pile_cardinality, 12);
}

// Without the bin's good, a cluster is one object with its measured box, not a pile whose
// count assumes tennis balls; with it, the count follows from its size.
TEST(Detector, AnUnknownObjectTypeGivesObjectsNotPiles) {
  const ece::render::Scene s = ece::render::defaultBinScene();  // 7 tennis balls in a corner
  const Detection unknown = Detector(DetectorConfig{}).detect(ece::render::renderCloud(s), s.camera.X_WC);
  ASSERT_TRUE(unknown.ok()) << unknown.reason;
  ASSERT_EQ(unknown.geometry.clusters.size(), 1u);
  EXPECT_EQ(unknown.geometry.clusters[0].cardinality, 1);
  EXPECT_EQ(unknown.geometry.clusters[0].object_type, "");
  EXPECT_EQ(count(*unknown.graph, ece::EcKind::kObject), 1);
  EXPECT_EQ(count(*unknown.graph, ece::EcKind::kPile), 0);
  EXPECT_GT(unknown.geometry.clusters[0].box.half_extents_m.x(), 0.05);  // the measured box: the whole pile
  DetectOptions balls;
  balls.object_type = "tennis_ball_60g";
  const Detection known = Detector(DetectorConfig{}).detect(ece::render::renderCloud(s), s.camera.X_WC, balls);
  ASSERT_EQ(known.geometry.clusters.size(), 1u);
  EXPECT_NEAR(known.geometry.clusters[0].cardinality, 7, 2);
}

TEST(Detector, TableAgainstAWall) {
  const ece::render::Scene s = ece::render::loadSceneFile(kScenes + "table_wall.yaml").value();
  DetectOptions opt;
  opt.object_type = "cube";
  const Detection r = Detector(DetectorConfig{}).detect(ece::render::renderCloud(s), s.camera.X_WC, opt);
  ASSERT_TRUE(r.ok()) << r.reason;
  const ece::render::GroundTruth gt = ece::render::groundTruth(s);
  EXPECT_NEAR(r.geometry.support.height(), 0.72, 0.005);
  ASSERT_EQ(r.geometry.walls.size(), 1u);
  EXPECT_LT(angleDeg(r.geometry.walls[0].inward_normal, gt.walls[0].inward_normal), 1.0);
  EXPECT_NEAR(r.geometry.walls[0].offset, gt.walls[0].offset, 0.005);
  EXPECT_EQ(r.geometry.edges.size(), 3u);  // the three open table sides
  EXPECT_TRUE(r.geometry.corners.empty());
  ASSERT_EQ(r.geometry.clusters.size(), 2u);
  int piles = 0;
  for (const auto& c : r.geometry.clusters) piles += c.cardinality > 1 ? 1 : 0;
  EXPECT_EQ(piles, 1);  // the five cubes; the cylinder stands alone
  EXPECT_NEAR(r.geometry.walls[0].support_angle_deg, 90.0, 0.5);
}

// The wall's angle to the support is measured, not assumed: the same wall leaning back 4 deg
// (about its length, x, away from the table) meets it at 94 deg on the free side, in the
// graph too.
TEST(Detector, AWallsAngleToTheSupportIsMeasured) {
  ece::render::Scene s = ece::render::loadSceneFile(kScenes + "table_wall.yaml").value();
  s.walls[0].X_WW = s.walls[0].X_WW * Eigen::AngleAxisd(-4.0 * 3.14159265358979 / 180, Eigen::Vector3d::UnitX());
  DetectOptions opt;
  opt.object_type = "cube";
  const Detection r = Detector(DetectorConfig{}).detect(ece::render::renderCloud(s), s.camera.X_WC, opt);
  ASSERT_TRUE(r.graph) << r.reason;
  ASSERT_EQ(r.geometry.walls.size(), 1u);
  EXPECT_NEAR(r.geometry.walls[0].support_angle_deg, 94.0, 0.7);
  EXPECT_NEAR(r.graph->nodes[*r.graph->find("wall_0")].support_angle_deg, 94.0, 0.7);
  // A board standing on the table's far edge, leaning back 15 deg, is no wall for the
  // default search (vertical within 6 deg); a wider vertical_tolerance_deg finds it, at 105.
  s.walls[0].X_WW = Eigen::Translation3d(0, 0.31, 0.72) *
                    Eigen::AngleAxisd(-15.0 * 3.14159265358979 / 180, Eigen::Vector3d::UnitX());
  s.walls[0].height = 0.4;
  const ece::PointCloud sloped = ece::render::renderCloud(s);
  EXPECT_TRUE(Detector(DetectorConfig{}).detect(sloped, s.camera.X_WC, opt).geometry.walls.empty());
  DetectorConfig wide;
  wide.vertical_tolerance_deg = 20;
  const Detection w = Detector(wide).detect(sloped, s.camera.X_WC, opt);
  ASSERT_EQ(w.geometry.walls.size(), 1u);
  EXPECT_NEAR(w.geometry.walls[0].support_angle_deg, 105.0, 1.0);
}

// Boxes standing on the support (rendered as small tables: filled tops) are objects: the
// table carries them, also under a stack, and their faces are no walls. In a bin, its floor.
TEST(Detector, BoxesOnATableOrInABinAreObjectsNotTheSupportOrWalls) {
  const auto box = [](double x, double y, double top, double l, double w, double h) {
    ece::render::Table b;
    b.length = l;
    b.width = w;
    b.thickness = h;
    b.X_WT = Eigen::Translation3d(x, y, top) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    return b;
  };
  ece::render::Scene table;
  table.ground_z = 0;
  ece::render::Table t;
  t.length = 1.0;
  t.width = 0.8;
  t.X_WT.translation() = Eigen::Vector3d(0, 0, 0.72);
  // Box tops of 9 % and 8 % of the table (mOSD's boxes fill as much of the view).
  table.tables = {t, box(-0.22, 0.08, 0.84, 0.30, 0.24, 0.12), box(0.2, -0.12, 0.80, 0.30, 0.22, 0.08),
                  box(0.2, -0.12, 0.86, 0.16, 0.12, 0.06)};  // the last stands on the second
  table.noise = {0.001, 0.0, 0.01, 5};
  table.camera.X_WC = ece::render::lookAt({0.0, -0.55, 1.35}, {0.0, 0.0, 0.72});
  ece::render::Scene bin = ece::render::defaultBinScene();
  bin.objects.clear();
  bin.tables = {box(-0.14, 0.04, 0.13, 0.24, 0.2, 0.12), box(0.15, -0.06, 0.09, 0.22, 0.2, 0.08)};
  for (const auto& [scene, support_z, walls] :
       {std::tuple{table, 0.72, std::size_t(0)}, std::tuple{bin, 0.01, std::size_t(4)}}) {
    const Detection r = Detector(DetectorConfig{}).detect(ece::render::renderCloud(scene), scene.camera.X_WC);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_NEAR(r.geometry.support.height(), support_z, 0.005);
    EXPECT_EQ(r.geometry.walls.size(), walls);
    EXPECT_GE(r.geometry.clusters.size(), 2u);
  }
}

// Fig. 6.9's outside corner: two faces of a box on a table, seen from outside.
TEST(Detector, OutsideCornerOnATable) {
  ece::render::Scene s;
  s.ground_z = 0;
  ece::render::Table t;
  t.length = 1.0;
  t.width = 0.8;
  t.X_WT.translation() = Eigen::Vector3d(0, 0, 0.72);
  s.tables.push_back(t);
  ece::render::Wall a, b;  // an L of two boards, outer faces towards -x and -y
  a.length = 0.4;
  a.height = 0.25;
  a.X_WW = Eigen::Translation3d(0.0, 0.19, 0.72) * Eigen::AngleAxisd(3.14159265358979 / 2, Eigen::Vector3d::UnitZ());
  b.length = 0.4;
  b.height = 0.25;
  b.X_WW.translation() = Eigen::Vector3d(0.19, 0.0, 0.72);
  s.walls = {a, b};
  s.noise = {0.001, 0.0, 0.01, 3};
  s.camera.X_WC = ece::render::lookAt({-0.35, -0.45, 1.9}, {0.0, 0.0, 0.72});
  const Detection r = Detector(DetectorConfig{}).detect(ece::render::renderCloud(s), s.camera.X_WC);
  ASSERT_TRUE(r.graph) << r.reason;
  ASSERT_GE(r.geometry.walls.size(), 2u);
  bool found = false;
  for (const auto& c : r.geometry.corners)
    if (std::abs(c.angle_deg - 270) < 2 && (c.position.head<2>() - Eigen::Vector2d(-0.01, -0.01)).norm() < 0.03)
      found = true;
  EXPECT_TRUE(found);
}

TEST(Detector, KnownBinFindsThePoseAndEmitsThePredefinedGraph) {
  for (double yaw_deg : {0.0, 25.0, -60.0}) {
    ece::render::Scene s = ece::render::defaultBinScene();
    const Eigen::Isometry3d X = Eigen::Translation3d(0.04, -0.03, 0.0) *
                                Eigen::AngleAxisd(yaw_deg * 3.14159265358979 / 180, Eigen::Vector3d::UnitZ());
    s.bins[0].X_WB = X * s.bins[0].X_WB;
    for (auto& o : s.objects) o.X_WO = X * o.X_WO;
    DetectorConfig cfg;
    cfg.known_bin.enabled = true;
    cfg.object_type = "tennis_ball_60g";  // the installation's good
    const Detection r = Detector(cfg).detect(ece::render::renderCloud(s), s.camera.X_WC);
    ASSERT_TRUE(r.ok()) << yaw_deg << ": " << r.reason;
    const SupportSurface& S = r.geometry.support;
    EXPECT_LT((S.X_WS.translation() - s.bins[0].X_WB.translation()).norm(), 0.005) << yaw_deg;
    // The bin is symmetric: its length axis is known up to sign.
    EXPECT_GT(std::abs(S.X_WS.linear().col(0).dot(s.bins[0].X_WB.linear().col(0))),
              std::cos(1.0 * 3.14159265358979 / 180))
        << yaw_deg;
    EXPECT_EQ(r.graph->nodes.size(), 10u);
    EXPECT_EQ(count(*r.graph, ece::EcKind::kCorner), 4);
    EXPECT_EQ(count(*r.graph, ece::EcKind::kPile), 1);
    EXPECT_LT(r.time_ms, 50.0);  // generous: timing belongs to perception_bench
  }
}

TEST(Detector, KnownBinWithoutBinFails) {
  ece::render::Scene s = ece::render::loadSceneFile(kScenes + "table_wall.yaml").value();
  s.walls.clear();
  DetectorConfig cfg;
  cfg.known_bin.enabled = true;
  cfg.known_bin.floor_height_m = 0.72;
  const Detection r = Detector(cfg).detect(ece::render::renderCloud(s), s.camera.X_WC);
  EXPECT_EQ(r.error, DetectError::kNoBin);
  EXPECT_NE(r.reason.find("known bin:"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace ece::perception
