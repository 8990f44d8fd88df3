#include "common/belief/belief.hpp"

#include <gtest/gtest.h>

using namespace ece;

namespace {
const char* kPointUrdf = R"(<robot name="point">
  <link name="world"/><link name="px"/>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="x" type="prismatic"><parent link="world"/><child link="px"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="px"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";

robot::CollisionChecker floorChecker() {
  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::fromUrdfString(kPointUrdf));
  robot::Environment env;
  robot::Obstacle floor;
  floor.name = "floor";
  floor.kind = robot::Obstacle::Kind::kPlane;
  floor.size = Eigen::Vector3d(10, 10, 0);
  env.obstacles.push_back(floor);
  return robot::CollisionChecker(model, env, {"tip"}, 0.01);
}

TEST(Belief, StatisticsOfKnownParticles) {
  belief::Belief b({Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0), Eigen::Vector2d(0, 2), Eigen::Vector2d(2, 2)});
  EXPECT_TRUE(b.mean().isApprox(Eigen::Vector2d(1, 1)));
  EXPECT_TRUE(b.covariance().isApprox(Eigen::Matrix2d::Identity()));
  EXPECT_NEAR(b.sqrtTrace(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(b.maxDistanceTo(Eigen::Vector2d(1, 1)), std::sqrt(2.0), 1e-12);
}

TEST(Belief, InitialBeliefIsSeededGaussian) {
  belief::Rng a(42), b(42), c(43);
  const Eigen::Vector2d q0(0.5, -0.5), sigma(0.2, 0.1);
  const auto b1 = belief::sampleInitialBelief(q0, sigma, 2000, a);
  const auto b2 = belief::sampleInitialBelief(q0, sigma, 2000, b);
  const auto b3 = belief::sampleInitialBelief(q0, sigma, 2000, c);
  EXPECT_EQ(b1.particles()[17], b2.particles()[17]);
  EXPECT_NE(b1.particles()[17], b3.particles()[17]);
  EXPECT_NEAR(b1.mean()[0], 0.5, 0.02);
  EXPECT_NEAR(std::sqrt(b1.covariance()(0, 0)), 0.2, 0.01);
  EXPECT_NEAR(std::sqrt(b1.covariance()(1, 1)), 0.1, 0.005);
  EXPECT_NEAR(b1.covariance()(0, 1), 0.0, 0.003);
}

TEST(Belief, MotionNoiseScalesWithSqrtOfStepLength) {
  belief::MotionModel m{Eigen::Vector2d(0.2, 0.0)};
  belief::Rng rng(1);
  const Eigen::Vector2d dq(0.04, 0.0);  // |dq| = 0.04 -> std 0.2 * 0.2 = 0.04 on joint 0
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd d = m.perturb(dq, rng);
    EXPECT_EQ(d[1], 0.0);  // zero sigma on joint 1: noise-free (WAM last joint in Table 3.1)
    sum += d[0];
    sum2 += d[0] * d[0];
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.04, 0.002);
  EXPECT_NEAR(sd, 0.04, 0.002);
  EXPECT_TRUE(m.perturb(Eigen::Vector2d::Zero(), rng).isZero());  // no motion, no noise
}

TEST(Belief, BadInitialParametersThrow) {
  belief::Rng rng(1);
  EXPECT_THROW(belief::sampleInitialBelief(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones(), 0, rng),
               std::invalid_argument);
  EXPECT_THROW(belief::sampleInitialBelief(Eigen::Vector2d::Zero(), Eigen::Vector3d::Ones(), 5, rng),
               std::invalid_argument);
  EXPECT_THROW(belief::sampleInitialBelief(Eigen::Vector2d(std::nan(""), 0), Eigen::Vector2d::Ones(), 5, rng),
               std::invalid_argument);
  EXPECT_THROW(belief::sampleInitialBelief(Eigen::Vector2d::Zero(), Eigen::Vector2d(-1, 0), 5, rng),
               std::invalid_argument);
}

TEST(Belief, ValidityNeedsAllParticlesValidAndOneContactState) {
  auto checker = floorChecker();
  belief::Belief free_b({Eigen::Vector2d(0, 0.3), Eigen::Vector2d(0.1, 0.4)});
  EXPECT_TRUE(belief::checkBelief(free_b, checker).valid);
  EXPECT_TRUE(free_b.contact().empty());

  belief::Belief touching({Eigen::Vector2d(0, 0.055), Eigen::Vector2d(0.3, 0.052)});
  const auto v = belief::checkBelief(touching, checker);
  ASSERT_TRUE(v.valid);
  ASSERT_EQ(touching.contact().contacts.size(), 1u);

  belief::Belief mixed({Eigen::Vector2d(0, 0.055), Eigen::Vector2d(0.3, 0.3)});
  const auto m = belief::checkBelief(mixed, checker);
  EXPECT_FALSE(m.valid);
  EXPECT_TRUE(m.contact_mismatch);
  EXPECT_EQ(m.invalid_particle, 1);

  belief::Belief colliding({Eigen::Vector2d(0, 0.3), Eigen::Vector2d(0.3, 0.0)});
  const auto c = belief::checkBelief(colliding, checker);
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.reason, robot::Validity::kPenetration);
}

}  // namespace
