#include "common/robot/robot_model.hpp"
#include "common/robot/collision.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

using ece::robot::RobotModel;

namespace {
const std::string kRobots = std::string(ECE_SHARED_DIR) + "/data/robots/";

struct RealRobot {
  std::string file;
  std::string tool;
  int dof;
};

void PrintTo(const RealRobot& r, std::ostream* os) { *os << r.file; }

Eigen::VectorXd randomConfig(const RobotModel& m, std::mt19937_64& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(m.lowerLimits()[i], m.upperLimits()[i])(rng);
  return q;
}

// Rotation vector of R (axis * angle) for small differences.
Eigen::Vector3d logRotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

class RealUrdf : public ::testing::TestWithParam<RealRobot> {};

TEST_P(RealUrdf, LoadsWithLimitsAndCollisionShapes) {
  const auto m = RobotModel::fromUrdfFile(kRobots + GetParam().file);
  EXPECT_EQ(m.dof(), GetParam().dof);
  EXPECT_GE(m.linkIndex(GetParam().tool), 0);
  int shapes = 0;
  for (const auto& l : m.links()) shapes += static_cast<int>(l.collision.size());
  EXPECT_GT(shapes, 5);  // primitives and meshes (mesh_test.cpp)
  for (int i = 0; i < m.dof(); ++i) EXPECT_LT(m.lowerLimits()[i], m.upperLimits()[i]);
}

TEST_P(RealUrdf, JacobianMatchesFiniteDifferences) {
  const auto m = RobotModel::fromUrdfFile(kRobots + GetParam().file);
  const int tool = m.linkIndex(GetParam().tool);
  std::mt19937_64 rng(7);
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomConfig(m, rng);
    const Eigen::MatrixXd J = m.jacobian(q, tool);
    const Eigen::Isometry3d X0 = m.linkPose(q, tool);
    for (int i = 0; i < m.dof(); ++i) {
      Eigen::VectorXd qp = q;
      qp[i] += h;
      const Eigen::Isometry3d X1 = m.linkPose(qp, tool);
      const Eigen::Vector3d v = (X1.translation() - X0.translation()) / h;
      const Eigen::Vector3d w = logRotation(X1.linear() * X0.linear().transpose()) / h;
      EXPECT_NEAR((v - J.block<3, 1>(0, i)).norm(), 0.0, 1e-4) << "dof " << i;
      EXPECT_NEAR((w - J.block<3, 1>(3, i)).norm(), 0.0, 1e-4) << "dof " << i;
    }
  }
}

TEST_P(RealUrdf, ForwardKinematicsComposesJointTransforms) {
  // FK at q = 0 equals the product of fixed joint origins along the chain, and moving only
  // the first joint rotates the tool about the first joint axis (rigid-body consistency).
  const auto m = RobotModel::fromUrdfFile(kRobots + GetParam().file);
  const int tool = m.linkIndex(GetParam().tool);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.dof());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::vector<const ece::robot::Joint*> chain;
  for (int l = tool; m.links()[static_cast<size_t>(l)].parent_joint >= 0;) {
    const auto& j = m.joints()[static_cast<size_t>(m.links()[static_cast<size_t>(l)].parent_joint)];
    chain.insert(chain.begin(), &j);
    l = j.parent_link;
  }
  for (const auto* j : chain) X = X * j->X_PJ;
  EXPECT_TRUE(m.linkPose(q0, tool).isApprox(X, 1e-12));
  // Rigid-body consistency: rotating joint 0 preserves the distance between the tool and the
  // first moving link's origin (both are downstream of joint 0's axis point).
  Eigen::VectorXd q1 = q0;
  q1[0] = 0.7;
  const auto fk0 = m.forwardKinematics(q0);
  const auto fk1 = m.forwardKinematics(q1);
  EXPECT_NEAR((fk0[static_cast<size_t>(tool)].translation() - fk0[1].translation()).norm(),
              (fk1[static_cast<size_t>(tool)].translation() - fk1[1].translation()).norm(), 1e-9);
  EXPECT_FALSE(fk0[static_cast<size_t>(tool)].isApprox(fk1[static_cast<size_t>(tool)], 1e-6));
}

TEST_P(RealUrdf, RandomConfigurationsSometimesSelfCollide) {
  // Real arms fold onto themselves in part of their joint range (uniform samples, seed 11:
  // iiwa ~0.2 %, Panda ~26 %, UR5 ~50 % -- its shoulder lift swings the upper arm through the
  // base). q = 0 is the reference configuration whose touching pairs are allowed.
  auto m = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(kRobots + GetParam().file));
  ece::robot::CollisionChecker c(m, ece::robot::Environment{}, {}, 0.01);
  EXPECT_GE(static_cast<int>(c.selfCollisionPairs().size()), m->dof());
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m->dof()).cwiseMax(m->lowerLimits()).cwiseMin(m->upperLimits());
  EXPECT_TRUE(c.check(q0).valid());
  std::mt19937_64 rng(11);
  int self = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) self += c.check(randomConfig(*m, rng)).reason == ece::robot::Validity::kSelfCollision;
  EXPECT_GT(self, 0);
  EXPECT_LT(self, n * 9 / 10);  // adjacent links, which always touch, are not checked
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, RealUrdf,
                         ::testing::Values(RealRobot{"iiwa14/iiwa14_spheres_collision.urdf", "iiwa_link_ee", 7},
                                           RealRobot{"panda/panda_arm.urdf", "panda_link8", 7},
                                           RealRobot{"panda/panda_arm_meshes.urdf", "panda_link8", 7},
                                           RealRobot{"panda/panda_arm_hand.urdf", "panda_hand", 9},
                                           RealRobot{"ur5/ur5_spherized.urdf", "tool0", 6}));

const char* kPlanarUrdf = R"(<robot name="planar">
  <link name="base"/>
  <link name="l1"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="l2"><collision name="rod_capsule"><geometry><cylinder radius="0.05" length="0.5"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="x" type="prismatic"><parent link="base"/><child link="l1"/><axis xyz="1 0 0"/><limit lower="-1" upper="2" effort="1" velocity="1"/></joint>
  <joint name="th" type="continuous"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/></joint>
  <joint name="tipj" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
</robot>)";

TEST(RobotModel, PrismaticContinuousFixedChain) {
  const auto m = RobotModel::fromUrdfString(kPlanarUrdf);
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.jointNames(), (std::vector<std::string>{"x", "th"}));
  EXPECT_TRUE(m.isContinuous(1));
  const Eigen::Vector2d q(0.3, M_PI / 2);
  const Eigen::Vector3d p = m.linkPose(q, m.linkIndex("tip")).translation();
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(0.3, 0.5, 0.0), 1e-12));
  const Eigen::MatrixXd J = m.jacobian(q, m.linkIndex("tip"));
  EXPECT_TRUE(J.col(0).head<3>().isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(J.col(1).head<3>().isApprox(Eigen::Vector3d(-0.5, 0, 0), 1e-12));
  EXPECT_TRUE(J.col(1).tail<3>().isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(m.links()[static_cast<size_t>(m.linkIndex("l2"))].collision.at(0).kind,
            ece::robot::CollisionShape::Kind::kCapsule);
  // Continuous joints never violate limits; prismatic ones do.
  EXPECT_TRUE(m.withinLimits(Eigen::Vector2d(0.0, 10.0)));
  EXPECT_FALSE(m.withinLimits(Eigen::Vector2d(2.5, 0.0)));
  EXPECT_FALSE(m.withinLimits(Eigen::Vector2d(std::nan(""), 0.0)));
}

TEST(RobotModel, BadInputsNameTheProblem) {
  EXPECT_THROW(RobotModel::fromUrdfString("not xml at all"), ece::Error);
  EXPECT_THROW(RobotModel::fromUrdfString("<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" "
                                          "type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>"),
               ece::Error);
  EXPECT_THROW(RobotModel::fromUrdfFile("/nonexistent/robot.urdf"), ece::Error);
  try {
    RobotModel::fromUrdfString(R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="nolimit" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/></joint></robot>)");
    FAIL() << "prismatic joint without limits must be rejected";
  } catch (const ece::Error& e) {
    EXPECT_NE(std::string(e.what()).find("nolimit"), std::string::npos) << e.what();
  }
  for (const std::string type : {"floating", "planar"}) {
    try {
      RobotModel::fromUrdfString(R"(<robot name="r"><link name="world"/><link name="base"/><joint name="free" type=")" +
                                 type + R"("><parent link="world"/><child link="base"/></joint></robot>)");
      FAIL() << type << " joint accepted";
    } catch (const ece::Error& e) {
      EXPECT_EQ(std::string(e.what()), "joint 'free': type " + type +
                                           " is not supported (only revolute, continuous, prismatic, fixed): the "
                                           "planners move a robot whose base is fixed; fix the base to the world "
                                           "with a fixed joint");
    }
  }
  const auto m = RobotModel::fromUrdfString(kPlanarUrdf);
  EXPECT_THROW(m.forwardKinematics(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

// A two-link arm whose every numeric field can be replaced by a hostile value: {{key}} in
// the template is the field, `values` overrides the defaults below.
std::string armUrdf(const std::map<std::string, std::string>& values) {
  std::map<std::string, std::string> v = {{"link_origin", "0 0 0.1"},
                                          {"box", "0.1 0.2 0.3"},
                                          {"sphere", "0.05"},
                                          {"cyl_r", "0.05"},
                                          {"cyl_l", "0.4"},
                                          {"mass", "1"},
                                          {"ixx", "0.01"},
                                          {"ixy", "0"},
                                          {"joint_xyz", "0 0 0.5"},
                                          {"joint_rpy", "0 0 0"},
                                          {"axis", "0 0 1"},
                                          {"lower", "-1"},
                                          {"upper", "1"},
                                          {"mimic", "1"},
                                          {"visual_box", "1 1 1"}};
  for (const auto& [k, x] : values) v[k] = x;
  return "<robot name='arm'>"
         "<link name='base'><collision><geometry><sphere radius='0.1'/></geometry></collision></link>"
         "<link name='l1'>"
         "<inertial><mass value='" +
         v["mass"] + "'/><inertia ixx='" + v["ixx"] + "' ixy='" + v["ixy"] +
         "' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial>"
         "<visual><geometry><box size='" +
         v["visual_box"] +
         "'/></geometry></visual>"
         "<collision><origin xyz='" +
         v["link_origin"] + "'/><geometry><box size='" + v["box"] +
         "'/></geometry></collision>"
         "<collision><geometry><sphere radius='" +
         v["sphere"] +
         "'/></geometry></collision>"
         "<collision name='c_capsule'><geometry><cylinder radius='" +
         v["cyl_r"] + "' length='" + v["cyl_l"] +
         "'/></geometry></collision></link>"
         "<link name='l2'/>"
         "<joint name='j1' type='revolute'><parent link='base'/><child link='l1'/><origin xyz='" +
         v["joint_xyz"] + "' rpy='" + v["joint_rpy"] + "'/><axis xyz='" + v["axis"] + "'/><limit lower='" + v["lower"] +
         "' upper='" + v["upper"] +
         "' effort='1' velocity='1'/></joint>"
         "<joint name='j2' type='revolute'><parent link='l1'/><child link='l2'/><axis xyz='1 0 0'/>"
         "<limit lower='-1' upper='1' effort='1' velocity='1'/><mimic joint='j1' multiplier='" +
         v["mimic"] + "'/></joint></robot>";
}

std::string loadError(const std::string& urdf, const ece::robot::UrdfOptions& limits = {}) {
  try {
    RobotModel::fromUrdfString(urdf, limits);
  } catch (const ece::Error& e) {
    return e.what();
  }
  return "<loaded>";
}

TEST(RobotModel, HostileNumbersAreRejectedNamingTheElement) {
  const auto good = RobotModel::fromUrdfString(armUrdf({}));
  ASSERT_EQ(good.dof(), 1);
  EXPECT_EQ(good.links()[static_cast<size_t>(good.linkIndex("l1"))].collision.size(), 3u);
  const std::vector<std::pair<std::map<std::string, std::string>, std::string>> cases = {
      {{{"link_origin", "nan nan nan"}}, "link 'l1' collision 0: origin xyz is not finite (nan nan nan)"},
      {{{"link_origin", "1e999 0 0"}}, "link 'l1' collision 0: origin xyz is not finite (1e999 0 0)"},
      {{{"link_origin", "1e7 0 0"}}, "link 'l1' collision 0: origin xyz 1e+07 0 0 is beyond 1e+06 m"},
      {{{"joint_xyz", "nan nan nan"}}, "joint 'j1': origin xyz is not finite (nan nan nan)"},
      {{{"joint_xyz", "1e999 0 0"}}, "joint 'j1': origin xyz is not finite (1e999 0 0)"},
      {{{"joint_rpy", "0 inf 0"}}, "joint 'j1': origin rpy is not finite (0 inf 0)"},
      {{{"box", "-1 -1 -1"}}, "link 'l1' collision 0: box size -1 -1 -1 is not positive"},
      {{{"box", "0.1 0 0.1"}}, "link 'l1' collision 0: box size 0.1 0 0.1 is not positive"},
      {{{"box", "nan 1 1"}}, "link 'l1' collision 0: box size is not finite (nan 1 1)"},
      {{{"visual_box", "-1 1 1"}}, "link 'l1' visual 0: box size -1 1 1 is not positive"},
      {{{"sphere", "-0.5"}}, "link 'l1' collision 1: sphere radius -0.5 is not positive"},
      {{{"sphere", "1e999"}}, "link 'l1' collision 1: sphere radius is not finite (1e999)"},
      {{{"cyl_r", "0"}}, "link 'l1' collision 2: cylinder radius 0 is not positive"},
      {{{"cyl_l", "-0.4"}}, "link 'l1' collision 2: cylinder length -0.4 is not positive"},
      {{{"axis", "0 0 0"}}, "joint 'j1': axis 0 0 0 is zero"},
      {{{"axis", "nan 0 1"}}, "joint 'j1': axis xyz is not finite (nan 0 1)"},
      {{{"lower", "2"}, {"upper", "1"}}, "joint 'j1': limit lower 2 is greater than upper 1"},
      {{{"upper", "1e999"}}, "joint 'j1': limit upper is not finite (1e999)"},
      {{{"upper", "1e300"}}, "joint 'j1': limit -1 1e+300 is beyond 1e+06"},
      {{{"mass", "nan"}}, "link 'l1' inertial: mass value is not finite (nan)"},
      {{{"mass", "-1"}}, "link 'l1' inertial: mass -1 is negative"},
      {{{"ixx", "nan"}}, "link 'l1' inertial: inertia ixx is not finite (nan)"},
      {{{"ixy", "-inf"}}, "link 'l1' inertial: inertia ixy is not finite (-inf)"},
      {{{"ixx", "-0.01"}}, "link 'l1' inertial: inertia diagonal -0.01 0.01 0.01 has a negative entry"},
      {{{"mimic", "nan"}}, "joint 'j2': mimic multiplier is not finite (nan)"},
      // Malformed (not a non-finite number): urdfdom's own error, no longer a link that
      // silently loses its collision geometry.
      {{{"box", "1 1"}}, "URDF does not parse: Parser found 2 elements but 3 expected"},
  };
  for (const auto& [values, expected] : cases) {
    const std::string error = loadError(armUrdf(values));
    EXPECT_NE(error.find(expected), std::string::npos) << "got:      " << error << "\nexpected: " << expected;
  }
  // Not checked (decision in robot_model.hpp): the inertia triangle inequality.
  EXPECT_EQ(loadError(armUrdf({{"ixx", "5"}})), "<loaded>");
}

// An n-joint chain of boxes, as a hostile client would generate one.
std::string chainUrdf(int joints) {
  std::string urdf = "<robot name='chain'><link name='l0'/>";
  for (int i = 1; i <= joints; ++i) {
    urdf +=
        "<link name='l" + std::to_string(i) +
        "'><collision><geometry><box size='0.1 0.1 0.1'/></geometry></collision></link>"
        "<joint name='j" +
        std::to_string(i) + "' type='revolute'><parent link='l" + std::to_string(i - 1) + "'/><child link='l" +
        std::to_string(i) +
        "'/><origin xyz='0 0 0.1'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>";
  }
  return urdf + "</robot>";
}

TEST(RobotModel, SizeLimitsAreCheckedBeforeTheModelIsBuilt) {
  const std::string chain = chainUrdf(100);
  EXPECT_EQ(RobotModel::fromUrdfString(chain).dof(), 100);  // no limits by default
  EXPECT_EQ(loadError(chain, {.max_urdf_bytes = 1000}),
            "URDF is " + std::to_string(chain.size()) + " bytes, more than max_urdf_bytes = 1000");
  EXPECT_EQ(loadError(chain, {.max_joints = 64}), "robot has 100 joints, more than max_joints = 64");
  EXPECT_EQ(loadError(chain, {.max_links = 64}), "robot has 101 links, more than max_links = 64");
  EXPECT_EQ(
      RobotModel::fromUrdfString(chain, {.max_urdf_bytes = chain.size(), .max_joints = 100, .max_links = 101}).dof(),
      100);
  const std::string path = testing::TempDir() + "/chain100.urdf";
  std::ofstream(path) << chain;
  try {
    RobotModel::fromUrdfFile(path, {.max_urdf_bytes = 1000});
    FAIL() << "file over max_urdf_bytes loaded";
  } catch (const ece::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bytes, more than max_urdf_bytes = 1000"), std::string::npos) << e.what();
  }
}

// Every robot in the shared data and every shipped scene's robot loads under the motion
// planner's default limits (common/planning RequestLimits; repeated here, since common/robot
// does not link common/planning) with at least 2x margin.
TEST(RobotModel, EveryShippedRobotLoadsWithinTheDefaultLimitsWithMargin) {
  const ece::robot::UrdfOptions half{.max_urdf_bytes = 128 * 1024, .max_joints = 32, .max_links = 32};
  std::vector<std::string> files;
  for (const std::string& root :
       {std::string(ECE_SHARED_DIR) + "/data/robots", std::string(ECE_SOURCE_DIR) + "/deploy/scenes"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
      if (e.path().extension() == ".urdf") files.push_back(e.path().string());
    }
  }
  EXPECT_GE(files.size(), 10u);
  for (const std::string& f : files) {
    try {
      const auto m = RobotModel::fromUrdfFile(f, half);
      EXPECT_GT(m.dof(), 0) << f;
    } catch (const ece::Error& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
}

}  // namespace
