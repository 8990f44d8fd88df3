// The public PCL sample scans in shared/data/pointclouds (no extrinsics: gravity from the
// scene with a per-sensor up hint). Expected values were measured once with this detector
// and checked against the overlays (ece_detect --overlay): the table plane is found, its
// pose in the sensor frame is stable to a few millimetres / a fraction of a degree.
#include "services/perception/detector.hpp"
#include "services/perception/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace ece::perception {
namespace {

const std::string kData = std::string(ECE_SHARED_DIR) + "/data/pointclouds/";

struct Scan {
  Detection result;
  Eigen::Vector3d normal_sensor;  // support normal in the sensor frame
  double distance_m = 0;          // sensor to support plane
  int count(ece::EcKind k) const {
    int n = 0;
    if (result.graph)
      for (const auto& node : result.graph->nodes) n += node.kind == k ? 1 : 0;
    return n;
  }
};

Scan run(const std::string& file, const Eigen::Vector3d& up_hint, double distance_m = 0.006, double max_range_m = 4.0) {
  DetectorConfig cfg;
  cfg.gravity = DetectorConfig::Gravity::kScene;
  cfg.up_hint = up_hint;
  cfg.plane_distance_m = distance_m;
  cfg.max_range_m = max_range_m;
  // A laser scan is sparse far from the scanner: connect plane inliers over larger gaps.
  if (max_range_m > 10) cfg.connect_cell_m = 0.1;
  const Detector det(cfg);
  Scan s;
  s.result = det.detect(loadPcd(kData + file));
  const SupportSurface& S = s.result.geometry.support;
  s.normal_sensor = s.result.X_W_sensor.linear().transpose() * S.normal();
  s.distance_m = std::abs(S.height());  // the world origin is the sensor
  std::cout << file << ": " << toString(s.result.error) << " normal_sensor " << s.normal_sensor.transpose()
            << " distance " << s.distance_m << " size " << S.size.transpose() << " walls "
            << s.count(ece::EcKind::kWall) << " edges " << s.count(ece::EcKind::kEdge) << " objects+piles "
            << s.count(ece::EcKind::kObject) + s.count(ece::EcKind::kPile) << " time " << s.result.time_ms << " ms\n";
  return s;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / 3.14159265358979323846;
}

TEST(RealScans, TableSceneMugStereo) {
  const Scan s = run("table_scene_mug_stereo_textured.pcd", {0, -1, 0});
  ASSERT_TRUE(s.result.graph.has_value()) << s.result.reason;
  EXPECT_TRUE(s.result.ok()) << s.result.reason;
  EXPECT_LT(angleDeg(s.normal_sensor, Eigen::Vector3d(0.0162, -0.8377, -0.5459)), 1.0);
  EXPECT_NEAR(s.distance_m, 0.529, 0.01);
  EXPECT_NEAR(s.result.geometry.support.size.x(), 0.526, 0.03);
  EXPECT_GE(s.count(ece::EcKind::kObject) + s.count(ece::EcKind::kPile), 1);  // the mug
}

TEST(RealScans, MilkCartonTabletop) {
  const Scan s = run("milk_cartoon_all_small_clorox.pcd", {0, 1, 0});  // this sensor frame has y up, z backwards
  ASSERT_TRUE(s.result.graph.has_value()) << s.result.reason;
  EXPECT_TRUE(s.result.ok()) << s.result.reason;
  EXPECT_LT(angleDeg(s.normal_sensor, Eigen::Vector3d(0.0069, 0.8222, 0.5691)), 1.0);
  EXPECT_NEAR(s.distance_m, 0.465, 0.01);
  EXPECT_GE(s.count(ece::EcKind::kObject) + s.count(ece::EcKind::kPile), 3);  // carton, bottle, box
}

TEST(RealScans, RoomScanFloor) {
  // A 360 degree laser scan, z up; laser noise needs a wider inlier band.
  const Scan s = run("room_scan1.pcd", {0, 0, 1}, 0.02, 30.0);
  ASSERT_TRUE(s.result.graph.has_value()) << s.result.reason;
  // The floor (not the ceiling: a support lies below the sensor), 1.27 m below the scanner;
  // an empty room floor has no object, which the detector reports.
  EXPECT_LT(angleDeg(s.normal_sensor, Eigen::Vector3d(-0.0214, 0.0051, 0.9998)), 1.0);
  EXPECT_NEAR(s.distance_m, 1.273, 0.02);
  EXPECT_EQ(s.result.error, DetectError::kNoObject);
  // The floor-to-ceiling wall beside it, although furniture hides its foot and the floor's
  // rectangle ends 0.56 m short of it.
  double longest = 0, height = 0;
  for (const WallPlane& w : s.result.geometry.walls)
    if (w.length() > longest) {
      longest = w.length();
      height = w.top_z - s.result.geometry.support.height();
    }
  EXPECT_GT(longest, 3.5);
  EXPECT_GT(height, 2.3);
}

// The twelve labelled mOSD tabletop scans (Kinect-class, boxes, stacked boxes, occluded and
// cylindric objects; floor and walls cropped away): the table is the support in every scene
// (not a box top), no walls (no object's side), nearly every object in an object node.
TEST(RealScans, LabelledTabletopsTheTableNoWallsTheObjects) {
  const std::string dir = kData + "mosd-learn/";
  int scenes = 0, found = 0, total = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".pcd") continue;
    DetectorConfig cfg;
    cfg.gravity = DetectorConfig::Gravity::kScene;  // no hint: the largest plane is the table
    const ece::PointCloud cloud = loadPcd(e.path().string());
    const std::vector<std::uint32_t> labels = loadPcdLabels(e.path().string());
    ASSERT_EQ(labels.size(), cloud.points.size()) << e.path();
    const Detection r = Detector(cfg).detect(cloud);
    const LabelScore sc = scoreAgainstLabels(cloud, labels, r, cfg);
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(r.ok()) << name << ": " << r.reason;
    EXPECT_GE(sc.support_iou, 0.9) << name;
    EXPECT_GE(sc.support_precision, 0.95) << name;
    EXPECT_EQ(sc.walls, 0) << name;
    EXPECT_GE(sc.object_nodes, 1) << name;
    found += sc.objects_found;
    total += sc.objects_total;
    ++scenes;
  }
  EXPECT_EQ(scenes, 12);
  EXPECT_GE(found, 0.9 * total) << found << " of " << total << " objects";
}

// A scan without a label field has no labels.
TEST(RealScans, AScanWithoutLabelsHasNone) {
  EXPECT_TRUE(loadPcdLabels(kData + "table_scene_mug_stereo_textured.pcd").empty());
}

// Stability: the same scan twice gives the same graph (RANSAC is seeded).
TEST(RealScans, Deterministic) {
  const Scan a = run("table_scene_mug_stereo_textured.pcd", {0, -1, 0});
  const Scan b = run("table_scene_mug_stereo_textured.pcd", {0, -1, 0});
  ASSERT_TRUE(a.result.graph && b.result.graph);
  EXPECT_EQ(a.result.graph->nodes.size(), b.result.graph->nodes.size());
  EXPECT_EQ(a.result.graph->edges.size(), b.result.graph->edges.size());
  EXPECT_DOUBLE_EQ(a.distance_m, b.distance_m);
}

}  // namespace
}  // namespace ece::perception
