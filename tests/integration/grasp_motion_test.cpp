// Motion feasibility of grasp strategies: the approach and slide phases built from the
// strategy geometry, solved in-process by the motion planner (the service sends the same
// requests over DDS).
#include "services/grasp_planner/bin_picking.hpp"
#include "services/grasp_planner/motion_feasibility.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"
#include "services/motion_planner/motion_planner.hpp"

#include "common/robot/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>

namespace ece::grasp {
namespace {

using test::tableScene;
using test::WallSetup;

const GraspStrategy* findKind(const std::vector<GraspStrategy>& all, StrategyKind kind) {
  for (const GraspStrategy& s : all) {
    if (s.kind == kind && !s.usesConnectPile()) return &s;
  }
  return nullptr;
}

class MotionFeasibility : public ::testing::Test {
 protected:
  GraspPlanner planner{test::defaultConfig()};
  GraspRequest request;

  GraspStrategy strategy(const EceGraph& g, StrategyKind kind) {
    const auto all = planner.enumerate(g, request);
    const GraspStrategy* s = all ? findKind(*all, kind) : nullptr;
    EXPECT_TRUE(s) << "no " << toString(kind) << " strategy; " << all.error();
    return s ? *s : GraspStrategy{};
  }
};

TEST_F(MotionFeasibility, WallGraspApproachesAndSlidesIntoTheWall) {
  const EceGraph g = tableScene(5, WallSetup::kBeside);  // wall W at x = 0.1
  const GraspStrategy s = strategy(g, StrategyKind::kWall);
  const MotionQueries q = motionQueries(g, s, request, planner.config().hardware);
  ASSERT_EQ(q.infeasible, "");
  ASSERT_EQ(q.phases.size(), 2u);
  EXPECT_EQ(q.phases[0].name, "approach");
  EXPECT_EQ(q.phases[1].name, "slide");
  // The approach descends; the slide stays at one height and moves towards +x (the wall).
  const auto& a = q.phases[0].request;
  EXPECT_GT(a.q_start.z(), a.q_goal.z() + 0.05);
  const auto& sl = q.phases[1].request;
  EXPECT_NEAR(sl.q_start.z(), sl.q_goal.z(), 1e-9);
  EXPECT_GT(sl.q_goal.x(), sl.q_start.x() + 0.05);

  for (const MotionPhase& ph : q.phases) {
    const motion_planner::PlanResult r = motion_planner::planMotion(ph.request);
    ASSERT_TRUE(r.solved()) << ph.name << ": " << r.error;
    ASSERT_FALSE(r.policy.nodes().empty());
  }
  // At the slide's end the hand touches the wall and the table, and penetrates nothing.
  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::fromUrdfString(sl.robot_urdf));
  robot::CollisionChecker checker(model, sl.environment, sl.sensing_links, sl.params.contact_tolerance);
  const robot::StateCheck end = checker.check(sl.q_goal);
  ASSERT_TRUE(end.valid()) << robot::toString(end.reason);
  std::set<std::string> touched;
  for (const robot::Contact& c : end.contact.contacts) {
    touched.insert(sl.environment.obstacles[static_cast<std::size_t>(c.surface / 6)].name);
  }
  EXPECT_EQ(touched, (std::set<std::string>{"S", "W"}));
}

TEST_F(MotionFeasibility, PileInTheOpenSlidesItsFullDistance) {
  const EceGraph g = tableScene(25, WallSetup::kReachable);  // wall far away at x = 0.45
  const GraspStrategy s = strategy(g, StrategyKind::kPileAlone);
  const MotionQueries q = motionQueries(g, s, request, planner.config().hardware);
  ASSERT_EQ(q.infeasible, "");
  ASSERT_EQ(q.phases.size(), 2u);
  const auto& sl = q.phases[1].request;
  EXPECT_NEAR((sl.q_goal - sl.q_start).norm(), planner.config().hardware.strategy.slide_distance_m, 0.006);
  for (const MotionPhase& ph : q.phases) {
    const motion_planner::PlanResult r = motion_planner::planMotion(ph.request);
    EXPECT_TRUE(r.solved()) << ph.name << ": " << r.error;
  }
}

TEST_F(MotionFeasibility, SlideThroughAPileIntoAWallIsBlocked) {
  const EceGraph g = tableScene(25, WallSetup::kBeside);  // the 0.30 m slide would cross W
  const GraspStrategy s = strategy(g, StrategyKind::kPileAlone);
  const MotionQueries q = motionQueries(g, s, request, planner.config().hardware);
  EXPECT_NE(q.infeasible.find("slide: blocked by W"), std::string::npos) << q.infeasible;
}

TEST_F(MotionFeasibility, TouchDownBehindAWallIsRejectedBeforePlanning) {
  EceGraph g = tableScene(25, WallSetup::kBeside);
  // Turn the pile around: the hand now comes down on the far side of the pile, inside W.
  g.nodes[*g.find("P")].X_WN.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const GraspStrategy s = strategy(g, StrategyKind::kPileAlone);
  const MotionQueries q = motionQueries(g, s, request, planner.config().hardware);
  EXPECT_TRUE(q.phases.empty());
  EXPECT_NE(q.infeasible.find("approach: the hand at the pre-approach point (0.13"), std::string::npos) << q.infeasible;
  EXPECT_NE(q.infeasible.find("penetration"), std::string::npos) << q.infeasible;
}

TEST_F(MotionFeasibility, EnvironmentHasTheSurfaceAndWallSlabs) {
  const EceGraph g = tableScene(5, WallSetup::kBeside);
  const MotionCheckParams& p = planner.config().hardware.motion_check;
  const robot::Environment env = motionEnvironment(g, p);
  ASSERT_EQ(env.obstacles.size(), 2u);
  EXPECT_EQ(env.obstacles[0].name, "S");
  EXPECT_NEAR(env.obstacles[0].X_WO.translation().z(), -p.slab_thickness_m / 2, 1e-12);
  EXPECT_NEAR(env.obstacles[0].size.x(), 1.0, 1e-12);
  EXPECT_EQ(env.obstacles[1].name, "W");
  // Behind the wall plane x = 0.1 (normal -x), from the table up to wall_height_m.
  EXPECT_NEAR(env.obstacles[1].X_WO.translation().x(), 0.1 + p.slab_thickness_m / 2, 1e-12);
  EXPECT_NEAR(env.obstacles[1].X_WO.translation().z(), p.wall_height_m / 2, 1e-12);
  EXPECT_NEAR(env.obstacles[1].size.x(), 0.6, 1e-12);  // on the table: as long as seen

  // A wall at the table's border, seen over a third of it (a bin's near wall, occluded):
  // the slab runs along the whole side, so the arm check cannot pass the unseen part.
  EceGraph border = g;
  EceNode& w = border.nodes[*border.find("W")];
  w.X_WN.translation() = Eigen::Vector3d(0.5, 0.2, 0.0);
  w.extent_m = 0.3;
  const robot::Environment bin = motionEnvironment(border, p);
  EXPECT_NEAR(bin.obstacles[1].size.x(), 1.0, 1e-9);
  EXPECT_NEAR(bin.obstacles[1].X_WO.translation().y(), 0.0, 1e-9);
}

TEST_F(MotionFeasibility, FloatingHandUrdfLoadsWithTheStrategyOrientation) {
  const MotionCheckParams& p = planner.config().hardware.motion_check;
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.26, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const std::string urdf = floatingHandUrdf(R, p, Eigen::Vector3d(-1, -2, -3), Eigen::Vector3d(1, 2, 3));
  const robot::RobotModel m = robot::RobotModel::fromUrdfString(urdf);
  ASSERT_EQ(m.dof(), 3);
  EXPECT_EQ(m.jointNames(), (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_DOUBLE_EQ(m.lowerLimits()[1], -2);
  EXPECT_DOUBLE_EQ(m.upperLimits()[2], 3);
  const int hand = m.linkIndex("hand");
  ASSERT_GE(hand, 0);
  ASSERT_EQ(m.links()[static_cast<std::size_t>(hand)].collision.size(), 1u);
  const Eigen::Isometry3d X = m.links()[static_cast<std::size_t>(hand)].collision[0].X_LS;
  EXPECT_TRUE(X.linear().isApprox(R, 1e-9));
  // Translation only: the link pose at q is the translation q.
  const Eigen::Vector3d q(0.2, -0.1, 0.4);
  EXPECT_TRUE(m.linkPose(q, hand).translation().isApprox(q, 1e-12));
}

// With an arm the motion planner plans the arm's approach in joint space: one phase, the
// arm's URDF from its home to the first pose's configuration among the bin's slabs, which
// rrt_connect solves; its path is what plan() checks and keeps.
TEST_F(MotionFeasibility, WithAnArmTheApproachIsTheArmInJointSpace) {
  auto hw = parseHardwareConfig("arm:\n  robot: {urdf: " + std::string(ECE_SHARED_DIR) +
                                "/data/robots/panda/panda_arm_hand.urdf, base_xyz: [0.5, -0.1, 0], base_rpy: [0, 0, "
                                "3.141592653589793],\n          tcp_link: panda_hand, tcp_xyz: [0, 0, 0.1034], tcp_rpy: "
                                "[0, -1.5707963267948966, 0]}\n  seed_rad: [0, -0.3, 0, -2.2, 0, 1.9, 0.785, 0.04, 0.04]\n");
  ASSERT_TRUE(hw) << hw.error();
  PlannerConfig config = test::defaultConfig();
  config.hardware = *hw;
  GraspPlanner arm(config);
  const EceGraph bin = makeBinPickingGraph(10);
  std::vector<MotionPhase> asked;
  arm.setMotionChecker([&](const EceGraph& g, const GraspStrategy& s, const GraspRequest& r) {
    const MotionQueries q = motionQueries(g, s, r, config.hardware);
    if (!q.infeasible.empty()) return MotionVerdict::infeasible(q.infeasible);
    MotionVerdict v;
    for (const MotionPhase& ph : q.phases) {
      asked.push_back(ph);
      const motion_planner::PlanResult plan = motion_planner::planMotion(ph.request);
      if (!plan.solved()) return MotionVerdict::infeasible(ph.name + ": " + plan.error);
      for (const policy::PolicyNode& n : plan.policy.nodes()) v.arm_path.emplace_back(n.mean.data(), n.mean.data() + n.mean.size());
    }
    return v;
  });
  GraspRequest with_motion = request;
  with_motion.check_motion = true;
  const GraspPlanResult r = arm.plan(bin, with_motion);
  ASSERT_TRUE(r.success) << r.error;
  ASSERT_FALSE(asked.empty());
  const planning::PlanRequest& a = asked.back().request;
  EXPECT_EQ(asked.back().name, kArmApproachPhase);
  EXPECT_EQ(a.robot_urdf, config.hardware.arm.urdf);
  EXPECT_EQ(a.tool_link, "panda_hand");
  EXPECT_DOUBLE_EQ(a.q_start(3), -2.2);  // the home
  ASSERT_EQ(a.q_goal.size(), 9);
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(a.q_goal(i), r.strategy.arm_q[static_cast<std::size_t>(i)]);
  EXPECT_DOUBLE_EQ(a.params.contact_tolerance, config.hardware.arm.clearance_m);
  // The walls and the floor, in the arm's base frame (the robot stands 0.5 m along +x, turned).
  EXPECT_EQ(a.environment.obstacles.size(), armEnvironment(bin, config.hardware).obstacles.size());
  // Where the straight move is clear the checked path needs no waypoints; every kept one is
  // a whole arm configuration.
  for (const auto& q : r.strategy.arm_path) EXPECT_EQ(q.size(), 9u);
  EXPECT_TRUE(r.strategy.arm_straight_clash.empty() || !r.strategy.arm_path.empty()) << r.strategy.arm_straight_clash;
}

}  // namespace
}  // namespace ece::grasp
