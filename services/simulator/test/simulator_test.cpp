// The simulated arm, hand, contact/F-T model, contact events, watchdog, guard and command
// validation, stepped without real time.
#include "services/simulator/test/test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ece::simulator::test {
namespace {

TEST(Simulator, ReportsEveryActiveJointInModelOrder) {
  auto sim = makeSim();
  const auto names = sim->jointNames();
  ASSERT_EQ(names.size(), 9u);  // 7 arm joints + 2 fingers
  EXPECT_EQ(names.front(), "panda_joint1");
  EXPECT_EQ(names.back(), "panda_finger_joint2");
  EXPECT_EQ(sim->q().size(), 9);
  // The hand is open: fingers at their upper limit.
  EXPECT_NEAR(sim->q()[7], 0.04, 1e-12);
}

TEST(Simulator, JointTrackingRespectsVelocityLimits) {
  auto sim = makeSim("noise: {relative: 0.0}");
  Command c;
  c.type = CommandType::kJointPosition;
  c.joint_names = {"panda_joint1", "panda_joint4"};
  c.positions = {0.8, -1.5};
  const Eigen::VectorXd q0 = sim->q();
  double t_reached = -1;
  for (int i = 0; i < 300; ++i) {
    ASSERT_TRUE(sim->command(c));
    sim->step(0.01);
    for (int k = 0; k < 9; ++k) ASSERT_LE(std::abs(sim->qd()[k]), sim->velocityLimits()[k] + 1e-9) << "joint " << k;
    if (t_reached < 0 && std::abs(sim->q()[0] - 0.8) < 1e-6 && std::abs(sim->q()[3] + 1.5) < 1e-6)
      t_reached = sim->time();
  }
  ASSERT_GT(t_reached, 0) << "target not reached";
  // Joint 1 (0.8 rad at 0.5 x 2.175 rad/s) sets the pace: both arrive together.
  EXPECT_NEAR(t_reached, 0.8 / sim->velocityLimits()[0], 0.02);
  EXPECT_NEAR(sim->q()[1], q0[1], 1e-12);  // joints not named hold
  EXPECT_FALSE(sim->moving());
}

TEST(Simulator, CartesianPoseIsReachedByIkWithinLimits) {
  auto sim = makeSim();
  const Eigen::Isometry3d goal = topDown({0.1, 0.05, 0.25});
  stream(*sim, pose(goal), 3.0);
  const auto e = robot::poseError(sim->tcpPose(), goal);
  EXPECT_LT(e.head<3>().norm(), 1e-3);
  EXPECT_LT(e.tail<3>().norm(), 1e-2);
  EXPECT_TRUE(sim->setup().model.withinLimits(sim->q()));
}

TEST(Simulator, DescendingOntoTheBinFloorYieldsForceAtThePenetration) {
  auto sim = makeSim("{noise: {relative: 0.0, wrench_n: 0.0}, scene: {bin_tilt_deg: 0}}");
  const Eigen::Vector2d xy(0.0, -0.05);
  const double z0 = floorZ(*sim, xy);
  // Fingertip spheres (r = 12 mm) are centred on the TCP: contact at TCP height z0 + 0.012.
  placeAt(*sim, topDown({xy.x(), xy.y(), z0 + 0.04}));
  StepOutput all;
  stream(*sim, pose(topDown({xy.x(), xy.y(), z0 + 0.012 - 0.0025})), 1.5, &all);
  const double f_world_z = (sim->tcpPose().linear() * sim->wrench().force).z();
  // Two fingertips 2.5 mm deep x 2000 N/m: 10 N, pushing the hand up.
  EXPECT_GE(f_world_z, 4.0);
  EXPECT_NEAR(f_world_z, 2 * 2000 * 0.0025, 0.3);
  for (const SimContact& c : sim->physicalContacts()) EXPECT_NEAR(c.penetration_m, 0.0025, 1.5e-4);
  ASSERT_FALSE(all.contact_events.empty());
  EXPECT_TRUE(all.contact_events.front().made);
  bool floor = false;
  for (const robot::NamedContact& c : sim->contacts())
    if (c.surface == "bin_floor") {
      floor = true;
      EXPECT_GT(c.normal_W.z(), 0.99);
    }
  EXPECT_TRUE(floor);
  EXPECT_EQ(all.contact_events.front().contacts.front().surface, "bin_floor");
}

TEST(Simulator, SlidingIntoAWallPushesBackAgainstTheMotion) {
  // A wall higher than the hand, so that only its face (not its top) is touched.
  auto sim = makeSim(
      "noise: {relative: 0.0, wrench_n: 0.0}\n"
      "scene: {bins: [{name: bin, pose: {xyz: [0, 0, 0.01], yaw_deg: 0}, inner_size: [0.595, 0.395], "
      "wall_height: 0.25, wall_thickness: 0.01, floor_thickness: 0.01}]}");
  const render::Bin& b = sim->scene().renderScene().bins.front();
  const double x_wall = b.X_WB.translation().x() + b.inner_length / 2;  // +x wall's inner face
  const Eigen::Vector2d xy(x_wall - 0.05, 0.0);
  const double z = floorZ(*sim, xy) + 0.06;  // well above the floor
  placeAt(*sim, topDown({xy.x(), xy.y(), z}));
  StepOutput all;
  // Fingertips reach x_wall at TCP x = x_wall - 0.012; go 3 mm further.
  stream(*sim, pose(topDown({x_wall - 0.012 + 0.003, xy.y(), z})), 1.5, &all);
  const Eigen::Vector3d f_W = sim->tcpPose().linear() * sim->wrench().force;
  EXPECT_LT(f_W.x(), -4.0);           // against the +x motion
  EXPECT_LT(std::abs(f_W.z()), 0.5);  // no floor contact
  bool wall = false;
  for (const robot::NamedContact& c : sim->contacts())
    if (c.surface == "bin_wall_0") {
      wall = true;
      EXPECT_LT(c.normal_W.x(), -0.99);  // outward from the wall's inner face: -x
    }
  EXPECT_TRUE(wall);
}

TEST(Simulator, FrictionOpposesSlidingOnTheFloor) {
  auto sim = makeSim("noise: {relative: 0.0, wrench_n: 0.0}");
  const Eigen::Vector2d xy(-0.1, -0.05);
  const double z0 = floorZ(*sim, xy);
  placeAt(*sim, topDown({xy.x(), xy.y(), z0 + 0.012 - 0.002}));
  sim->step(0.01);
  // Slide along +x, pressing (the target follows the floor).
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
  for (int i = 1; i <= 40; ++i) {
    const double x = xy.x() + 0.0005 * i;  // 5 cm/s
    ASSERT_TRUE(sim->command(pose(topDown({x, xy.y(), floorZ(*sim, {x, xy.y()}) + 0.012 - 0.002}))));
    sim->step(0.01);
    f_W = sim->tcpPose().linear() * sim->wrench().force;
  }
  EXPECT_GT(f_W.z(), 3.0);
  EXPECT_LT(f_W.x(), -0.3 * 0.8 * f_W.z());  // mu = 0.3 against +x (tilt and speed ramp: 0.8)
}

TEST(Simulator, ContactMadeAndLostEvents) {
  auto sim = makeSim("noise: {relative: 0.0, wrench_n: 0.0}");
  const Eigen::Vector2d xy(0.05, -0.05);
  const double z0 = floorZ(*sim, xy);
  placeAt(*sim, topDown({xy.x(), xy.y(), z0 + 0.05}));
  StepOutput down, up;
  stream(*sim, pose(topDown({xy.x(), xy.y(), z0 + 0.010})), 1.0, &down);
  ASSERT_GE(down.contact_events.size(), 1u);
  EXPECT_TRUE(down.contact_events.front().made);
  EXPECT_FALSE(sim->contacts().empty());
  stream(*sim, pose(topDown({xy.x(), xy.y(), z0 + 0.05})), 1.0, &up);
  ASSERT_GE(up.contact_events.size(), 1u);
  EXPECT_FALSE(up.contact_events.back().made);
  EXPECT_TRUE(up.contact_events.back().contacts.empty());
  EXPECT_TRUE(sim->contacts().empty());
}

TEST(Simulator, WatchdogStopsAndHoldsWithoutCommands) {
  auto sim = makeSim();
  Command c;
  c.type = CommandType::kJointPosition;
  c.joint_names = {"panda_joint1"};
  c.positions = {2.5};
  ASSERT_TRUE(sim->command(c));  // once: a 2 s move, then silence
  std::vector<HealthOut> health;
  for (int i = 0; i < 80; ++i) {
    auto o = sim->step(0.01);
    health.insert(health.end(), o.health.begin(), o.health.end());
  }
  ASSERT_EQ(health.size(), 1u);
  EXPECT_EQ(health[0].source, "watchdog");
  EXPECT_NE(health[0].message.find("command_timeout_s = 0.5"), std::string::npos) << health[0].message;
  const double q_stop = sim->q()[0];
  EXPECT_LT(q_stop, 0.7);  // stopped after ~0.5 s at ~1.09 rad/s
  EXPECT_GT(q_stop, 0.4);
  for (int i = 0; i < 50; ++i) sim->step(0.01);
  EXPECT_EQ(sim->q()[0], q_stop);
  EXPECT_FALSE(sim->moving());
}

TEST(Simulator, GuardHoldsWhileTheForceExceedsMaxForce) {
  auto sim = makeSim("noise: {relative: 0.0, wrench_n: 0.0}");
  const Eigen::Vector2d xy(0.0, -0.05);
  const double z0 = floorZ(*sim, xy);
  placeAt(*sim, topDown({xy.x(), xy.y(), z0 + 0.03}));
  // Commanded 2 cm into the floor (40 N unguarded), guarded at 3 N.
  stream(*sim, pose(topDown({xy.x(), xy.y(), z0 - 0.01}), 3.0), 2.0);
  const double f = sim->wrench().force.norm();
  // The step that would pass the limit is cut where it reaches it (1/64 of a step: 0.08 N).
  EXPECT_GT(f, 3.0 - 0.2);
  EXPECT_LT(f, 3.0 + 0.2);
  EXPECT_TRUE(sim->guardHolding());
  const Eigen::VectorXd q_hold = sim->q();
  stream(*sim, pose(topDown({xy.x(), xy.y(), z0 - 0.01}), 3.0), 0.5);
  EXPECT_LT((sim->q() - q_hold).norm(), 1e-9);
  // Backing out under the same guard is allowed: it lowers the force.
  stream(*sim, pose(topDown({xy.x(), xy.y(), z0 + 0.05}), 3.0), 1.0);
  EXPECT_LT(sim->wrench().force.norm(), 0.1);
  EXPECT_GT(sim->tcpPose().translation().z(), z0 + 0.04);
}

TEST(Simulator, BadCommandsAreRejectedWithTheReason) {
  auto sim = makeSim();
  const Eigen::VectorXd q0 = sim->q();
  auto rejected = [&](const Command& c, const std::string& needle) {
    const Status s = sim->command(c);
    EXPECT_FALSE(s) << needle;
    EXPECT_NE(s.error().find(needle), std::string::npos) << s.error();
  };
  Command j;
  j.type = CommandType::kJointPosition;
  j.joint_names = {"elbow"};
  j.positions = {0.1};
  rejected(j, "joint_names[0] = 'elbow' is not an active joint of panda (joints: panda_joint1");
  j.joint_names = {"panda_joint1", "panda_joint2"};
  rejected(j, "positions has 1 values for 2 joint_names");
  j.positions = {0.1, std::nan("")};
  rejected(j, "positions[1] = nan is not finite");
  j.positions = {0.1, 3.0};
  rejected(j, "positions[1] = 3 is outside panda_joint2's limits");
  j.joint_names = {"panda_joint1", "panda_joint1"};
  j.positions = {0.1, 0.2};
  rejected(j, "appears twice");
  j.joint_names.clear();
  j.positions.clear();
  rejected(j, "joint_names is empty");
  Command p = pose(topDown({0, 0, 0.3}));
  p.orientation_xyzw = Eigen::Vector4d(0, 0, 0, 0.5);
  rejected(p, "CMD_CARTESIAN_POSE: pose.orientation is not a unit quaternion (norm 0.5)");
  p = pose(topDown({0, 0, 0.3}));
  p.position.x() = std::numeric_limits<double>::infinity();
  rejected(p, "pose.position is not finite");
  p = pose(topDown({0, 0, 0.3}));
  p.frame_id = "camera";
  rejected(p, "header.frame_id = 'camera'");
  p.frame_id = "world";
  p.max_force = -1;
  rejected(p, "max_force = -1 must be finite and >= 0");
  rejected(hand(1.5), "CMD_HAND: positions[0] = 1.5: closure must be in [0, 1]");
  Command h = hand(0.5);
  h.positions.clear();
  rejected(h, "positions is empty");
  Command v;
  v.type = CommandType::kJointVelocity;
  v.joint_names = {"panda_finger_joint1"};
  v.velocities = {0.1};
  rejected(v, "is a hand joint: use CMD_HAND");
  // Nothing moved, nothing is pending.
  for (int i = 0; i < 20; ++i) sim->step(0.01);
  EXPECT_LT((sim->q() - q0).norm(), 1e-12);
  EXPECT_FALSE(sim->moving());
}

TEST(Simulator, HandMovesAtItsSpeedAndStopHoldsEverything) {
  auto sim = makeSim();
  ASSERT_TRUE(sim->command(hand(1.0)));
  for (int i = 0; i < 30; ++i) sim->step(0.01);
  EXPECT_NEAR(sim->closure(), 0.3, 1e-9);  // 1 closure / s
  EXPECT_NEAR(sim->q()[7], 0.04 * 0.7, 1e-9);
  Command stop;
  stop.type = CommandType::kStop;
  ASSERT_TRUE(sim->command(stop));
  for (int i = 0; i < 30; ++i) sim->step(0.01);
  EXPECT_NEAR(sim->closure(), 0.3, 1e-9);
  EXPECT_FALSE(sim->moving());
}

}  // namespace
}  // namespace ece::simulator::test
