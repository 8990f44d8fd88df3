#include "common/robot/robot_model.hpp"
#include "common/robot/collision.hpp"

#include <gtest/gtest.h>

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
  EXPECT_GT(shapes, 5);  // sphere/primitive collision geometry is loaded, meshes ignored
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
  const auto m = RobotModel::fromUrdfString(kPlanarUrdf);
  EXPECT_THROW(m.forwardKinematics(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
