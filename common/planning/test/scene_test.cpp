#include "common/planning/scene.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace mp = ece::planning;

namespace {

std::string scenesDir() { return std::string(ECE_SOURCE_DIR) + "/deploy/scenes"; }

class ShippedScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, LoadsWithValidStartAndGoal) {
  const auto scene = mp::loadScene(scenesDir() + "/" + GetParam()).value();
  EXPECT_EQ(scene.name, GetParam());
  const auto& r = scene.request;
  auto model = std::make_shared<const ece::robot::RobotModel>(ece::robot::RobotModel::fromUrdfFile(r.robot_urdf_path));
  ASSERT_EQ(r.q_start.size(), model->dof());
  ASSERT_EQ(r.q_goal.size(), model->dof());
  EXPECT_TRUE(mp::validate(r.params, model->dof())) << mp::validate(r.params, model->dof()).error();
  ece::robot::CollisionChecker checker(model, r.environment, r.sensing_links, r.params.contact_tolerance);
  const auto s = checker.check(r.q_start);
  EXPECT_TRUE(s.valid()) << ece::robot::toString(s.reason);
  const auto g = checker.check(r.q_goal);
  EXPECT_TRUE(g.valid()) << ece::robot::toString(g.reason);
  EXPECT_GE(model->linkIndex(r.tool_link), 0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene,
                         ::testing::Values("grasping-pomdp", "grasping-maze", "grasping-large-maze",
                                           "wam-wall-deepening", "uman-windows"));

TEST(Scene, ErrorsNameTheFileAndField) {
  const auto dir = std::filesystem::temp_directory_path() / ("ece_scene_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "environment.yaml")
      << "obstacles:\n  - {name: a, type: box, position: [0, 0, 0], size: [1, -1, 1]}\n";
  std::ofstream(dir / "problem.yaml")
      << "robot: r.urdf\nenvironment: environment.yaml\ntool_link: t\nworkspace: {min: [0,0,0], max: [1,1,1]}\n"
         "q_start: [0, 0]\nq_goal: [1, 1]\nparameters: {sigma_init: 0.1, sigma_motion: 0.1}\n";
  auto bad = mp::loadScene(dir.string());
  ASSERT_FALSE(bad) << "negative size accepted";
  EXPECT_NE(bad.error().find("environment.yaml: obstacles[0].size"), std::string::npos) << bad.error();
  std::ofstream(dir / "environment.yaml") << "obstacles: []\n";
  std::ofstream(dir / "problem.yaml")
      << "robot: r.urdf\nenvironment: environment.yaml\ntool_link: t\nworkspace: {min: [0,0,0], max: [1,1,1]}\n"
         "q_start: [0, zero]\nq_goal: [1, 1]\n";
  bad = mp::loadScene(dir.string());
  ASSERT_FALSE(bad) << "non-numeric q_start accepted";
  EXPECT_NE(bad.error().find("problem.yaml: q_start[1]: expected a number, got 'zero'"), std::string::npos)
      << bad.error();
  EXPECT_FALSE(mp::loadScene((dir / "missing").string()));
  std::filesystem::remove_all(dir);
}

TEST(Scene, EnvironmentYamlParsesPlanesAndRejectsUnknownTypes) {
  const auto env = *mp::parseEnvironmentYaml(
      "obstacles:\n  - {name: floor, type: plane, position: [0, 0, 0], extent: [4, 4]}\n"
      "  - {name: wall, position: [1, 0, 0], rpy: [0, 0, 1.5707963], size: [0.1, 2, 1]}\n");
  ASSERT_EQ(env.obstacles.size(), 2u);
  EXPECT_EQ(env.surfaceCount(), 7);
  EXPECT_TRUE(env.surfaceNormal(6).isApprox(Eigen::Vector3d::UnitY(), 1e-6));  // wall +x face rotated by 90 deg
  EXPECT_EQ(mp::parseEnvironmentYaml("obstacles:\n  - {name: s, type: sphere, position: [0, 0, 0]}\n").error(),
            "obstacles[0].type: 'sphere' (expected box or plane)");
  EXPECT_EQ(mp::parseEnvironmentYaml("obstacles: 3\n").error(), "obstacles: expected a list");
  EXPECT_FALSE(mp::parseEnvironmentYaml("obstacles: [\n"));
}

}  // namespace
