// The grasp picture of the demo bin (common/render's default scene: the Sec. 7.2.2 bin with
// seven tennis balls in its (-x, -y) corner), with a small ECE graph of that bin built here
// and a wall strategy's automaton written with the Soma conventions.
#include "common/vis/grasp_picture.hpp"

#include "common/hybrid_automaton/soma_conventions.hpp"
#include "common/render/depth_camera.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <unistd.h>

namespace ece::vis {
namespace {

namespace fs = std::filesystem;

constexpr double kFloorZ = 0.01;  // top of the bin floor
constexpr double kHalfLength = 0.595 / 2, kHalfWidth = 0.395 / 2;
constexpr double kRegion = 0.05;  // half height of the hand regions (finger length 0.1 m)

Eigen::Isometry3d frame(const Eigen::Vector3d& origin, const Eigen::Vector3d& x, const Eigen::Vector3d& z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x.normalized();
  X.linear().col(2) = z.normalized();
  X.linear().col(1) = X.linear().col(2).cross(X.linear().col(0));
  X.translation() = origin;
  return X;
}

EceNode node(const std::string& id, EcKind kind, const Eigen::Isometry3d& X_WN, const Eigen::Isometry3d& X_WB,
             const Eigen::Vector3d& half) {
  EceNode n;
  n.id = id;
  n.kind = kind;
  n.X_WN = X_WN;
  n.hand_region.X_WB = X_WB;
  n.hand_region.half_extents_m = half;
  n.orientations_deg = {0, 90, 180, 270};
  return n;
}

// The bin as perception would describe it: its floor, the -y wall, the (-x, -y) corner and the pile.
EceGraph binGraph() {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  EceGraph g;
  g.nodes.push_back(node("surface", EcKind::kSurface, frame({0, 0, kFloorZ}, Eigen::Vector3d::UnitX(), up),
                         frame({0, 0, kFloorZ + kRegion}, Eigen::Vector3d::UnitX(), up),
                         {kHalfLength, kHalfWidth, kRegion}));
  const Eigen::Vector3d n_wall = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d foot(0, -kHalfWidth, kFloorZ);
  g.nodes.push_back(node("wall_0", EcKind::kWall, frame(foot, up.cross(n_wall), n_wall),
                         frame(foot + n_wall * 0.025 + up * kRegion, n_wall.cross(up), up),
                         {kHalfLength, 0.025, kRegion}));
  const Eigen::Vector3d corner(-kHalfLength, -kHalfWidth, kFloorZ);
  const Eigen::Vector3d b = Eigen::Vector3d(1, 1, 0).normalized();
  g.nodes.push_back(node("corner_0", EcKind::kCorner, frame(corner, up.cross(b), b),
                         frame(corner + b * 0.05 + up * kRegion, b, up), {0.05, 0.05, 0.05}));
  EceNode pile = node("pile_0", EcKind::kPile, frame({-0.2105, -0.118, 0.04}, Eigen::Vector3d::UnitX(), up),
                      frame({-0.2105, -0.118, 0.04}, Eigen::Vector3d::UnitX(), up), {0.09, 0.082, 0.031});
  pile.pile_cardinality = 7;
  pile.object_type = "tennis_ball_60g";
  g.nodes.push_back(pile);
  buildEdges(g, HandParams{});
  return g;
}

// A wall grasp as the grasp planner writes it: a joint move home, the pre-approach pose
// above the floor (hand x along world +y), a guarded descent, a slide along world -x.
HybridAutomaton wallGraspAutomaton() {
  const soma::Writer w{soma::Conventions{}};
  Eigen::Matrix4d X_pre = Eigen::Matrix4d::Identity();
  X_pre.topLeftCorner<3, 3>() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_pre.topRightCorner<3, 1>() = Eigen::Vector3d(0.15, 0.08, 0.35);

  HaController home = w.jointController("go_home", "InterpolatedJointController", "joint_move");
  home.goal = Eigen::MatrixXd::Zero(7, 1);
  const HaController pre = w.cartesianMove("go_to_pre_approach", X_pre, 0.1);
  const HaController down = w.guardedMove("guarded_descent", "InterpolatedHTransformController", {0, 0, -0.25}, 0.05);
  HaController slide = w.taskController("slide_into_pile", "ForceHTransformController", "slide", 0.05);
  slide.goal = Eigen::Matrix4d::Identity();
  slide.goal_is_relative = true;
  Eigen::Matrix4d per_second = Eigen::Matrix4d::Identity();
  per_second.topRightCorner<3, 1>() = Eigen::Vector3d(0, 0.05, 0);  // hand +y = world -x
  slide.matrices["desired_displacement"] = per_second;
  slide.parameters["desired_distance"] = 0.2;
  slide.attributes["reference_frame"] = "EE";

  std::vector<soma::Step> steps;
  steps.push_back({w.mode("home", {home}), {{"home_reached", "approach", soma::Writer::elapsed(1)}}});
  steps.push_back({w.mode("approach", {pre}), {{"pre_approach_reached", "descend", w.converged(pre)}}});
  steps.push_back({w.mode("descend", {down}), {{"support_contact", "slide", soma::Writer::elapsed(1)}}});
  steps.push_back({w.mode("slide", {slide}), {{"slide_distance", "finished", soma::Writer::elapsed(1)}}});
  steps.push_back({w.mode("finished", {w.hold("hold_pose")}), {}});
  HybridAutomaton ha;
  ha.name = "grasp_wall_pile_0";
  w.finish(ha, std::move(steps));
  return ha;
}

render::Scene scene() {
  render::Scene s = render::defaultBinScene();
  s.noise = {};  // no dropout: every checked pixel sees the scene
  return s;
}

class GraspPicture : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ece_vis_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Pixel (u, v) of a world point through the renderer's own camera.
  static cv::Point pixelOf(const render::Camera& cam, const Eigen::Vector3d& p_W) {
    const Eigen::Vector3d p = cam.X_WC.inverse() * p_W;
    const auto& K = cam.intrinsics;
    return {static_cast<int>(std::lround(K.fx * p.x() / p.z() + K.cx)),
            static_cast<int>(std::lround(K.fy * p.y() / p.z() + K.cy))};
  }

  fs::path dir_;
};

bool dominant(const cv::Vec3b& bgr, int channel, int margin) {
  for (int k = 0; k < 3; ++k) {
    if (k != channel && bgr[channel] < bgr[k] + margin) return false;
  }
  return true;
}

TEST_F(GraspPicture, FittedIntrinsicsAreTheRenderers) {
  const render::Scene s = render::defaultBinScene();  // with its sensor noise and dropout
  const Result<PinholeIntrinsics> K = fitIntrinsics(render::renderCloud(s));
  ASSERT_TRUE(K) << K.error();
  EXPECT_NEAR(K->fx, s.camera.intrinsics.fx, 1.0);
  EXPECT_NEAR(K->fy, s.camera.intrinsics.fy, 1.0);
  EXPECT_NEAR(K->cx, s.camera.intrinsics.cx, 1.0);
  EXPECT_NEAR(K->cy, s.camera.intrinsics.cy, 1.0);
}

TEST_F(GraspPicture, HandPathFollowsTheAutomaton) {
  const std::vector<Eigen::Vector3d> p = handPath(wallGraspAutomaton());
  ASSERT_EQ(p.size(), 3u);
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3d(0.15, 0.08, 0.35), 1e-9)) << p[0].transpose();  // pre-approach
  EXPECT_TRUE(p[1].isApprox(Eigen::Vector3d(0.15, 0.08, 0.10), 1e-9)) << p[1].transpose();  // descended
  EXPECT_TRUE(p[2].isApprox(Eigen::Vector3d(-0.05, 0.08, 0.10), 1e-9)) << p[2].transpose();  // slid in hand +y
}

TEST_F(GraspPicture, ShowsTheGraphAndTheStrategyWhereTheCameraSeesThem) {
  const render::Scene s = scene();
  const PointCloud cloud = render::renderCloud(s);
  const GraspPictureStrategy strategy{{"surface", "wall_0", "pile_0"}, handPath(wallGraspAutomaton())};
  const std::string png = path("bin.png");
  const Status st = writeGraspPicture(png, cloud, s.camera.X_WC, binGraph(), strategy,
                                      "tennis_ball_60g  attempt 1  MoveHand(free,surface) "
                                      "MoveHand(surface,wall_0) GraspObject(pile_0,wall_0)  p=0.95");
  ASSERT_TRUE(st) << st.error();
  ASSERT_TRUE(fs::exists(png));
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  ASSERT_EQ(img.cols, int(cloud.width));
  ASSERT_EQ(img.rows, int(cloud.height));
  const auto at = [&](const Eigen::Vector3d& p_W) {
    const cv::Point uv = pixelOf(s.camera, p_W);
    EXPECT_TRUE(uv.inside(cv::Rect(0, 0, img.cols, img.rows))) << p_W.transpose();
    return img.at<cv::Vec3b>(uv);
  };

  // Floor inside wall_0's region (away from labels and edge lines): blue.
  const cv::Vec3b wall = at({-0.1, -0.185, kFloorZ});
  EXPECT_TRUE(dominant(wall, 0, 60)) << wall;
  // A ball away from the pile's label, also inside the corner's region: the pile wins, red.
  const cv::Vec3b pile = at({-0.2665, -0.118, 0.07});
  EXPECT_TRUE(dominant(pile, 2, 60)) << pile;
  // The open floor: green.
  const cv::Vec3b floor = at({0.12, 0.12, kFloorZ});
  EXPECT_TRUE(dominant(floor, 1, 40)) << floor;
  // Outside every region: grey, the near rim of the +x wall brighter than the far ground.
  const cv::Vec3b rim = at({0.3025, 0.05, 0.19}), ground = at({0.45, 0.05, 0.0});
  EXPECT_EQ(rim[0], rim[1]);
  EXPECT_EQ(rim[1], rim[2]);
  EXPECT_EQ(ground[0], ground[2]);
  EXPECT_GT(rim[0], ground[0] + 20);

  // The hand path: yellow where the midpoints of its two segments project.
  for (const Eigen::Vector3d& mid : {Eigen::Vector3d(0.15, 0.08, 0.225), Eigen::Vector3d(0.05, 0.08, 0.10)}) {
    const cv::Point uv = pixelOf(s.camera, mid);
    bool yellow = false;
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        const cv::Vec3b c = img.at<cv::Vec3b>(uv + cv::Point(du, dv));
        yellow = yellow || (c[2] > 200 && c[1] > 180 && c[0] < 80);
      }
    }
    EXPECT_TRUE(yellow) << "no path at " << mid.transpose() << " (pixel " << uv << ")";
  }

  // The caption bar darkens the top rows.
  const cv::Vec3b bar = img.at<cv::Vec3b>(3, img.cols - 3);
  EXPECT_LT(int(bar[0]) + bar[1] + bar[2], 3 * 70) << bar;
}

TEST_F(GraspPicture, BadInputsAreNamed) {
  const render::Scene s = scene();
  const PointCloud cloud = render::renderCloud(s);
  const EceGraph g = binGraph();
  const GraspPictureStrategy none;
  const auto errorAt = [&](const std::string& png, const PointCloud& c, const Eigen::Isometry3d& X) {
    const Status st = writeGraspPicture(png, c, X, g, none, "");
    EXPECT_FALSE(st);
    return st.error();
  };
  const auto error = [&](const std::string& png, const PointCloud& c) { return errorAt(png, c, s.camera.X_WC); };

  EXPECT_EQ(error(path("empty.png"), PointCloud{}), "cloud: empty (width 0, height 0, 0 points)");
  PointCloud flat = cloud;
  flat.width = flat.width * flat.height;
  flat.height = 1;
  EXPECT_EQ(error(path("flat.png"), flat),
            "cloud: not organized (height 1, width 307200); the picture needs an organized cloud (an image)");
  PointCloud blank = cloud;
  for (auto& p : blank.points) p.setConstant(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(error(path("blank.png"), blank),
            "cloud: 0 valid points in front of the camera do not span two image rows and columns; cannot fit the "
            "camera intrinsics");
  EXPECT_EQ(error(path("bin.jpg"), cloud), "png_path '" + path("bin.jpg") + "': must end in .png");
  const std::string missing = path("no_such_folder/bin.png");
  EXPECT_EQ(error(missing, cloud),
            "png_path '" + missing + "': folder '" + path("no_such_folder") + "' does not exist");
  fs::create_directories(path("taken.png"));  // a folder where the file should go
  EXPECT_EQ(error(path("taken.png"), cloud), "png_path '" + path("taken.png") + "': cannot write (Is a directory)");
  Eigen::Isometry3d bad = s.camera.X_WC;
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorAt(path("nan.png"), cloud, bad), "X_W_camera is not finite");
  EXPECT_FALSE(fs::exists(path("empty.png")));
}

}  // namespace
}  // namespace ece::vis
