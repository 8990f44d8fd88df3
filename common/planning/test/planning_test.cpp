#include "common/planning/params.hpp"
#include "common/planning/request.hpp"
#include "common/planning/scene.hpp"

#include "common/core/file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

namespace ece::planning {
namespace {

const std::string kScenes = std::string(ECE_SOURCE_DIR) + "/deploy/scenes";

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The README's parameter table is the users' reference: every field has its row, which
// starts with the name, Table 3.1 symbol, meaning, default and bounds of the description
// (the scene columns after them are free), and no row describes a field that is gone. On
// a mismatch the expected row start is printed, ready to paste.
TEST(PlannerParams, ReadmeTableMatchesTheFieldDescription) {
  const std::string readme = readText(ECE_README);
  ASSERT_FALSE(readme.empty()) << ECE_README;
  std::map<std::string, std::string> rows;  // name -> line
  std::istringstream in(readme);
  bool in_table = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| parameter | Table 3.1 | meaning | default | bounds |", 0) == 0) in_table = true;
    if (!in_table) continue;
    if (line.empty()) break;
    std::smatch m;
    if (std::regex_search(line, m, std::regex(R"(^\| `([a-z_]+)` \|)"))) rows[m[1].str()] = line;
  }
  ASSERT_FALSE(rows.empty()) << "no '| parameter | Table 3.1 | meaning | default | bounds |' table in " << ECE_README;
  const PlannerParams defaults;
  for (const ParamField& f : paramFields()) {
    const std::string value =
        f.kind == ParamField::Kind::kJointVector ? "per scene" : "`" + f.format(f.get(defaults)) + "`";
    const std::string expected = "| `" + f.name + "` | " + (f.symbol.empty() ? "–" : f.symbol) + " | " + f.meaning +
                                 " | " + value + " | " + f.bounds() + " |";
    const auto it = rows.find(f.name);
    if (it == rows.end()) {
      ADD_FAILURE() << "README has no row for parameter " << f.name << "; expected it to start with\n" << expected;
      continue;
    }
    EXPECT_EQ(it->second.substr(0, expected.size()), expected) << "expected the row to start with\n" << expected;
    rows.erase(it);
  }
  for (const auto& [name, line] : rows) ADD_FAILURE() << "README row for unknown parameter " << name;
}

TEST(PlannerParams, BoundsComeFromTheDescription) {
  PlannerParams p;
  p.sigma_init = Eigen::VectorXd::Zero(2);
  p.sigma_motion = Eigen::VectorXd::Constant(2, 0.1);
  EXPECT_TRUE(validate(p, 2));
  p.gamma = 2;
  EXPECT_EQ(validate(p, 2).error(), "gamma = 2 must be in [0, 1]");
  p.gamma = 0.3;
  p.particles = 0;
  EXPECT_EQ(validate(p, 2).error(), "particles = 0 must be in [1, 1e+06]");
  p.particles = 20;
  p.threads = 3;
  EXPECT_EQ(validate(p, 2).error(), "threads = 3 must be in [1, 2]");
  p.threads = 2;
  p.sigma_motion[1] = -1;
  EXPECT_EQ(validate(p, 2).error(), "sigma_motion[1] = -1 must be finite and >= 0");
  p.sigma_motion[1] = 0.1;
  EXPECT_EQ(validate(p, 3).error(), "sigma_init has 2 values, the robot has 3 joints");
  EXPECT_EQ(findParamField("delta_step")->problem(1e-5), "must be >= 0.0001");
  EXPECT_EQ(findParamField("sphere_samples")->problem(4.5), "must be an integer");
  EXPECT_EQ(findParamField("goal_space")->problem(2), "must be one of 0 (joint), 1 (tool)");
  EXPECT_EQ(findParamField("beta_init")->problem(0), "must be in (0, 1]");
  EXPECT_EQ(findParamField("goal_space")->format(1), "tool");
}

TEST(Scene, EveryShippedSceneLoadsAndValidates) {
  for (const auto& entry : std::filesystem::directory_iterator(kScenes)) {
    auto scene = loadScene(entry.path().string());
    ASSERT_TRUE(scene) << scene.error();
    scene->request.time_limit_s = 1;
    auto problem = makePlanningProblem(scene->request);
    EXPECT_TRUE(problem) << entry.path() << ": " << problem.error();
  }
}

class BadScene : public ::testing::Test {
 protected:
  std::string write(const std::string& problem_yaml) {
    const auto dir = std::filesystem::temp_directory_path() / "ece_planning_bad_scene";
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(kScenes + "/grasping-pomdp/gripper.urdf", dir / "gripper.urdf",
                               std::filesystem::copy_options::overwrite_existing);
    std::ofstream(dir / "environment.yaml")
        << "obstacles:\n  - {name: floor, type: box, position: [0, 0, 0], size: [1, 1, 1]}\n";
    std::ofstream(dir / "problem.yaml") << problem_yaml;
    return dir.string();
  }
  std::string problemYaml(const std::string& parameters) {
    return "robot: gripper.urdf\nenvironment: environment.yaml\ntool_link: hand\n"
           "workspace: {min: [0, 0, 0], max: [1, 0, 1]}\nq_start: [2, 4]\nq_goal: [6, 1]\n"
           "parameters:\n  sigma_init: 0.1\n  sigma_motion: [0.1, 0.1]\n" +
           parameters;
  }
};

TEST_F(BadScene, ErrorsNameTheFileAndKey) {
  auto s = loadScene(write(problemYaml("  gamma: high\n")));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("problem.yaml: parameters.gamma: expected a number, got 'high'"), std::string::npos)
      << s.error();
  s = loadScene(write(problemYaml("  gama: 0.3\n")));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("parameters.gama: not a known parameter"), std::string::npos) << s.error();
  s = loadScene(write(problemYaml("  goal_space: world\n")));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("parameters.goal_space: 'world' (expected joint or tool)"), std::string::npos) << s.error();
  s = loadScene(write(problemYaml("  slides: sometimes\n")));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("parameters.slides: 'sometimes' (expected off or on)"), std::string::npos) << s.error();
  s = loadScene(write(problemYaml("  slides: off\n")));
  ASSERT_TRUE(s) << s.error();
  EXPECT_FALSE(s->request.params.slides);
  s = loadScene(write(problemYaml("  sphere_samples: 2\n")));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("parameters.sphere_samples: must be in [4, 10000]"), std::string::npos) << s.error();
  // A scalar sigma means every joint.
  s = loadScene(write(problemYaml("  goal_space: tool\n")));
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(s->request.params.sigma_init.size(), 2);
  EXPECT_EQ(s->request.params.goal_space, GoalSpace::kTool);
  EXPECT_FALSE(loadScene("/nonexistent/scene"));
}

TEST(PlanningProblem, TheOneValidationNamesTheField) {
  auto scene = loadScene(kScenes + "/grasping-pomdp");
  ASSERT_TRUE(scene) << scene.error();
  PlanRequest r = scene->request;
  ASSERT_TRUE(makePlanningProblem(r));
  auto bad = r;
  bad.q_goal[1] = 99;
  EXPECT_NE(makePlanningProblem(bad).error().find("q_goal[1] = 99 is outside the joint limits"), std::string::npos);
  bad = r;
  bad.q_start.resize(3);
  EXPECT_EQ(makePlanningProblem(bad).error(), "q_start has 3 values, the robot has 2 joints");
  bad = r;
  bad.q_start[0] = std::nan("");
  EXPECT_EQ(makePlanningProblem(bad).error(), "q_start[0] is NaN");
  bad = r;
  bad.tool_link = "wrist";
  EXPECT_EQ(makePlanningProblem(bad).error(), "tool_link 'wrist' is not a link of the robot");
  bad = r;
  bad.sensing_links.push_back("palm2");
  EXPECT_NE(makePlanningProblem(bad).error().find("'palm2' is not a link of the robot"), std::string::npos);
  bad = r;
  {  // A frame without geometry can never touch anything: naming it a sensing link is a mistake.
    std::string urdf = ece::readFile(r.robot_urdf_path).value();
    urdf.insert(
        urdf.rfind("</robot>"),
        R"(<link name="tcp"/><joint name="tcp_fixed" type="fixed"><parent link="hand"/><child link="tcp"/></joint>)");
    bad.robot_urdf = urdf;
    bad.robot_urdf_path.clear();
    bad.sensing_links.push_back("tcp");
    EXPECT_EQ(makePlanningProblem(bad).error(),
              "sensing_links[2] 'tcp' has no collision geometry, so it can never "
              "touch anything (name a link with <collision>)");
  }
  bad = r;
  bad.params.gamma = -1;
  EXPECT_EQ(makePlanningProblem(bad).error(), "parameters: gamma = -1 must be in [0, 1]");
  bad = r;
  bad.time_limit_s = 0;
  EXPECT_EQ(makePlanningProblem(bad).error(), "time_limit_s = 0 must be positive");
  bad = r;
  bad.workspace_max.x() = -5;
  EXPECT_NE(makePlanningProblem(bad).error().find("workspace_min must be <= workspace_max"), std::string::npos);
  bad = r;
  bad.robot_urdf = "<robot";
  EXPECT_NE(makePlanningProblem(bad).error().find("robot_urdf does not load"), std::string::npos);
  // A parsed robot is used as it is: the URDF is not read again.
  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::fromUrdfFile(r.robot_urdf_path));
  bad = r;
  bad.robot = model;
  bad.robot_urdf_path = "/nonexistent.urdf";
  auto p = makePlanningProblem(bad);
  ASSERT_TRUE(p) << p.error();
  EXPECT_EQ(p->model, model);
}

}  // namespace
}  // namespace ece::planning
