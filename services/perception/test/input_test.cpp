#include "common/render/depth_camera.hpp"
#include "services/perception/depth_image.hpp"
#include "services/perception/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace ece::perception {
namespace {

TEST(DepthImage, PngMillimetresRoundTripAndDetect) {
  const ece::render::Scene s = ece::render::defaultBinScene();
  const ece::render::DepthImage d = ece::render::renderDepth(s.camera, s, s.noise);
  const std::string path = std::string(ECE_BINARY_DIR) + "/perception_test_depth.png";
  saveDepthPng(path, d.depth_m.data(), int(d.width), int(d.height));
  const auto& k = s.camera.intrinsics;
  const ece::PointCloud c = loadDepthImage(path, {k.fx, k.fy, k.cx, k.cy});
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
  EXPECT_EQ(c.frame_id, "camera_depth_optical_frame");
  const ece::PointCloud ref = ece::render::toPointCloud(d, s.camera);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < c.points.size(); i += 97) {
    if (!ref.points[i].allFinite()) {
      EXPECT_FALSE(c.points[i].allFinite());
      continue;
    }
    EXPECT_LT((c.points[i] - ref.points[i]).norm(), 0.001);  // mm quantisation
    ++checked;
  }
  EXPECT_GT(checked, 2000u);
  DetectorConfig cfg;
  cfg.frames["camera_depth_optical_frame"] = s.camera.X_WC;
  const Detection r = Detector(cfg).detect(c);
  EXPECT_TRUE(r.ok()) << r.reason;
  ASSERT_TRUE(r.graph);
  EXPECT_EQ(r.graph->nodes.size(), 10u);
  std::remove(path.c_str());
}

TEST(DepthImage, FloatMetresFilterAndErrors) {
  std::vector<float> z = {0.0f, 0.5f, std::nanf(""), 5.0f, 1.0f, 1.0f};
  DepthFilter f;
  f.max_m = 4.0;
  const ece::PointCloud c = depthToCloud(z.data(), 3, 2, {100, 100, 1, 0.5}, f);
  EXPECT_FALSE(c.points[0].allFinite());  // 0 = invalid
  EXPECT_NEAR(c.points[1].z(), 0.5, 1e-6);
  EXPECT_FALSE(c.points[2].allFinite());
  EXPECT_FALSE(c.points[3].allFinite());     // beyond max_m
  EXPECT_NEAR(c.points[4].x(), 0.0, 1e-6);   // u = 1 = cx
  EXPECT_NEAR(c.points[5].x(), 0.01, 1e-6);  // (2 - 1) / 100 * 1 m
  EXPECT_THROW(loadDepthImage("/nonexistent.png", {}), std::runtime_error);
  const std::string txt = std::string(ECE_BINARY_DIR) + "/perception_test_not_an_image.png";
  std::ofstream(txt) << "hello";
  EXPECT_THROW(loadDepthImage(txt, {}), std::runtime_error);
  std::remove(txt.c_str());
}

TEST(Pcd, MissingFileThrows) { EXPECT_THROW(loadPcd("/nonexistent.pcd"), std::runtime_error); }

// A wrong PointCloud2 layout never reaches the detector: decode names the field.
TEST(PointCloud2Input, BadLayoutsAreRejectedBeforeDetection) {
  ece::PointCloud2Layout m = ece::encodePointCloud2(ece::render::renderCloud(ece::render::defaultBinScene()));
  m.row_step -= 4;
  EXPECT_EQ(ece::decodePointCloud2(m).error(), "row_step = 10236 but width * point_step = 10240");
}

}  // namespace
}  // namespace ece::perception
