// Scene generation, grasping from a pile and releasing (tote / bin), faults and config errors.
#include "services/simulator/test/test_util.hpp"

#include <gtest/gtest.h>

namespace ece::simulator::test {
namespace {

SimScene defaultScene(std::uint64_t seed = 1) {
  auto spec = parseSceneSpec(configRoot()["scene"], kConfigDir).value();
  spec.seed = seed;
  return SimScene::create(spec).value();
}

TEST(Scene, PilesArePackedInsideTheBinByTheLowWall) {
  const SimScene s = defaultScene();
  const auto& objs = s.renderScene().objects;
  ASSERT_EQ(objs.size(), 15u);
  const render::Bin& b = s.renderScene().bins.front();
  const Eigen::Isometry3d B_inv = b.X_WB.inverse();
  double mean_y = 0;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const Eigen::Vector3d p = B_inv * objs[i].X_WO.translation();
    const double r = objectSpec(objs[i].type).radius_m;
    EXPECT_LE(std::abs(p.x()), b.inner_length / 2 - r + 1e-9);
    EXPECT_LE(std::abs(p.y()), b.inner_width / 2 - r + 1e-9);
    EXPECT_GT(p.z(), r - 1e-3);  // on the floor or above
    mean_y += p.y() / objs.size();
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GT((objs[i].X_WO.translation() - objs[j].X_WO.translation()).norm(), 2 * r - 1e-3) << i << " " << j;
  }
  // Tilted 5 deg towards +y: the pile lies along the +y wall.
  EXPECT_GT(mean_y, b.inner_width / 2 - 0.12);
  EXPECT_GT(b.X_WB.linear().col(2).y(), 0.08);  // the floor normal leans towards -y... up the slope
  // Seeded: the same seed places the same pile, another seed another.
  EXPECT_TRUE(defaultScene(1).renderScene().objects[3].X_WO.isApprox(objs[3].X_WO));
  EXPECT_FALSE(defaultScene(2).renderScene().objects[3].X_WO.isApprox(objs[3].X_WO));
  // The environment names the surfaces the contact events report.
  EXPECT_EQ(s.environment().obstacles[0].name, "bin_floor");
  EXPECT_EQ(s.environment().obstacles[1].name, "bin_wall_0");
  EXPECT_TRUE(s.isWall(1));
  EXPECT_FALSE(s.isWall(0));
}

TEST(Scene, ErrorsNameTheKey) {
  auto err = [](const std::string& text) { return parseSceneSpec(yaml::load(text, "t"), ".").error(); };
  EXPECT_NE(err("{bins: [{name: bin}], piles: [{type: banana, count: 3}]}")
                .find("scene.piles[0].type: unknown object type 'banana'"),
            std::string::npos);
  EXPECT_EQ(err("{bins: [{name: bin}], piles: [{type: cube, count: 0}]}"), "scene.piles[0].count: must be in [1, 500]");
  EXPECT_EQ(err("{bin_tilt_toward: up}"), "scene.bin_tilt_toward: expected one of +x, -x, +y, -y, got 'up'");
  EXPECT_EQ(err("{piles: [{type: cube, count: 2}]}"), "scene.piles: piles need a bin (scene.bins is empty)");
  EXPECT_EQ(err("{colour: red}"),
            "scene.colour: unknown key (known: camera, noise, ground_z, bins, tables, walls, objects, file, "
            "bin_tilt_deg, bin_tilt_toward, seed, piles, tote)");
  EXPECT_NE(
      SimScene::create(
          parseSceneSpec(yaml::load("{bins: [{name: bin}], piles: [{type: apple, count: 400}]}", "t"), ".").value())
          .error()
          .find("scene.piles[0]: 400 apple do not fit into bin 'bin'"),
      std::string::npos);
}

// The open hand sliding along the floor pushes what is in its way to the wall (the wall
// grasp's premise, Sec. 6.1.3), and leaves the rest where it is.
TEST(Scene, TheSlidingHandPushesObjectsInItsWayToTheWall) {
  SimScene s = defaultScene();
  const render::Bin& b = s.renderScene().bins.front();
  const auto& objs = s.renderScene().objects;
  std::size_t target = 0;  // the object nearest the -y half, pushed across the bin to +y
  for (std::size_t i = 0; i < objs.size(); ++i)
    if (objs[i].X_WO.translation().y() < objs[target].X_WO.translation().y()) target = i;
  const Eigen::Isometry3d X_BW = b.X_WB.inverse();
  const Eigen::Vector3d o0_B = X_BW * objs[target].X_WO.translation();
  const double r = objectSpec(objs[target].type).radius_m;
  std::vector<Eigen::Vector3d> before;
  for (const auto& o : objs) before.push_back(o.X_WO.translation());
  // Along +y in the bin's frame, 1 mm above the floor, from 0.1 m before the object to 5 cm
  // past the wall (the TCP itself would stop at the wall; the objects stop on their own).
  Eigen::Vector3d tcp_B(o0_B.x(), o0_B.y() - 0.1, o0_B.z() - r + 0.001);
  int moved = 0;
  while (tcp_B.y() < b.inner_width / 2 + 0.05) {
    const Eigen::Vector3d next = tcp_B + Eigen::Vector3d(0, 0.002, 0);
    moved = std::max(moved, s.push(b.X_WB * tcp_B, b.X_WB * next, 0.10));
    tcp_B = next;
  }
  EXPECT_GE(moved, 1);
  const Eigen::Vector3d o1_B = X_BW * objs[target].X_WO.translation();
  EXPECT_NEAR(o1_B.y(), b.inner_width / 2 - r, 1e-9);  // at the wall, its radius off it
  EXPECT_NEAR(o1_B.x(), o0_B.x(), 1e-9);               // straight ahead
  EXPECT_NEAR(o1_B.z(), o0_B.z(), 1e-9);
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const Eigen::Vector3d p0_B = X_BW * before[i];
    if (std::abs(p0_B.x() - o0_B.x()) > 0.05 + objectSpec(objs[i].type).radius_m + 1e-6) {  // out of the hand's way
      EXPECT_TRUE(objs[i].X_WO.translation().isApprox(before[i])) << i;
    }
  }
  // Lifted above the objects, or moving straight up, the hand pushes nothing.
  double top_B = 0.0;
  for (const auto& o : objs) top_B = std::max(top_B, (X_BW * o.X_WO.translation()).z() + objectSpec(o.type).radius_m);
  const Eigen::Vector3d high = b.X_WB * Eigen::Vector3d(o0_B.x(), 0.0, top_B + 0.01);
  EXPECT_EQ(s.push(high, high + b.X_WB.linear() * Eigen::Vector3d(0, 0.01, 0), 0.10), 0);
  const Eigen::Vector3d low = b.X_WB * Eigen::Vector3d(o1_B.x(), o1_B.y() - 0.02, o0_B.z() - r);
  EXPECT_EQ(s.push(low, low + Eigen::Vector3d(0, 0, 0.01), 0.10), 0);
}

// The TCP at the pile object nearest the low (+y) wall, fingers down around it.
Eigen::Isometry3d atPile(const Simulator& sim) {
  const auto& objs = sim.scene().renderScene().objects;
  Eigen::Vector3d best = objs.front().X_WO.translation();
  for (const auto& o : objs)
    if (o.X_WO.translation().y() > best.y()) best = o.X_WO.translation();
  return topDown(best + Eigen::Vector3d(0, 0, 0.005));
}

TEST(Simulator, ClosingInAPileHoldsObjectsThatLeaveTheSceneAndAreDeliveredInTheTote) {
  int successes = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    auto sim = makeSim("noise: {seed: " + std::to_string(seed) + "}");
    const std::size_t n0 = sim->scene().renderScene().objects.size();
    placeAt(*sim, atPile(*sim));
    StepOutput out;
    stream(*sim, hand(1.0), 1.0, &out);
    bool drawn = false;
    for (const HealthOut& h : out.health) {
      if (h.source != "grasp") continue;
      drawn = true;
      EXPECT_NE(h.message.find("pile of 15 tennis_ball_60g (support: wall"), std::string::npos) << h.message;
    }
    ASSERT_TRUE(drawn);
    const int k = sim->held().count;
    ASSERT_GE(k, 0);
    ASSERT_LE(k, 2);  // capacity for tennis balls
    EXPECT_EQ(sim->scene().renderScene().objects.size(), n0 - static_cast<std::size_t>(k));
    if (k == 0) continue;
    ++successes;
    EXPECT_TRUE(out.held_changed && out.scene_changed);
    // Lift, go to the tote, open: delivered.
    placeAt(*sim, topDown(sim->scene().tote()->centre_W + Eigen::Vector3d(0, 0, 0.1)));
    StepOutput open;
    stream(*sim, hand(0.0), 1.0, &open);
    EXPECT_EQ(sim->held().count, 0);
    EXPECT_EQ(sim->delivered(), k);
    EXPECT_TRUE(open.held_changed);
    EXPECT_EQ(sim->scene().renderScene().objects.size(), n0 - static_cast<std::size_t>(k));
  }
  EXPECT_GE(successes, 4);  // P(>= 1) = 0.97 for 15 light balls by a wall
}

// Same seed, same outcome: how many control cycles come before a grasp (timing, in the
// processes) does not change what it holds, although every cycle draws wrench noise.
TEST(Simulator, WhatAGraspHoldsDoesNotDependOnTheCyclesBeforeIt) {
  std::vector<int> counts[2];
  for (int wait_cycles : {0, 37}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      auto sim = makeSim("noise: {seed: " + std::to_string(seed) + ", wrench_n: 0.05}");
      placeAt(*sim, atPile(*sim));
      stream(*sim, hand(0.0), wait_cycles / 100.0);
      stream(*sim, hand(1.0), 1.0);
      counts[wait_cycles == 0 ? 0 : 1].push_back(sim->held().count);
    }
  }
  EXPECT_EQ(counts[0], counts[1]);
  EXPECT_NE(std::count(counts[0].begin(), counts[0].end(), counts[0].front()), 8) << "the seeds all drew the same";
}

// How the e2e tests make the hand take too many: the first grasp holds 2 whatever the draw,
// the second is the pile model's again.
TEST(Faults, GraspCountReplacesThePileModelsDrawOfThatGrasp) {
  auto sim = makeSim("faults: [{type: grasp_count, grasp: 1, count: 2, name: two}]");
  placeAt(*sim, atPile(*sim));
  StepOutput out;
  stream(*sim, hand(1.0), 1.0, &out);
  EXPECT_EQ(sim->held().count, 2);
  bool reported = false;
  for (const HealthOut& h : out.health) reported |= h.source == "fault" && h.message == "injected two: grasp 1 holds 2";
  EXPECT_TRUE(reported);
  StepOutput open;
  stream(*sim, hand(0.0), 1.0, &open);  // released over the bin: back into the pile
  EXPECT_EQ(sim->held().count, 0);
  StepOutput again;
  stream(*sim, hand(1.0), 1.0, &again);
  for (const HealthOut& h : again.health) {
    EXPECT_NE(h.source, "fault") << h.message;
    if (h.source == "grasp") {
      EXPECT_EQ(h.message.find("fault"), std::string::npos) << h.message;
    }
  }
  auto err = [](const std::string& text) { return parseFaults(yaml::load(text, "t")).error(); };
  EXPECT_EQ(err("[{type: grasp_count, grasp: 0}]"), "faults[0].grasp: must be >= 1 (the first grasp is 1)");
  EXPECT_EQ(err("[{type: grasp_count, count: -1}]"), "faults[0].count: must be >= 0");
  EXPECT_EQ(err("[{type: grasp_count, at_s: 1}]").rfind("faults[0].at_s: unknown key", 0), 0u);
}

TEST(Simulator, ObjectsReleasedOverTheBinReturnToThePile) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    auto sim = makeSim("noise: {seed: " + std::to_string(seed) + "}");
    const std::size_t n0 = sim->scene().renderScene().objects.size();
    placeAt(*sim, atPile(*sim));
    stream(*sim, hand(1.0), 1.0);
    if (sim->held().count == 0) continue;
    placeAt(*sim, topDown({0.0, 0.0, 0.3}));  // above the bin's centre
    StepOutput out;
    stream(*sim, hand(0.0), 1.0, &out);
    EXPECT_EQ(sim->held().count, 0);
    EXPECT_EQ(sim->delivered(), 0);
    EXPECT_EQ(sim->scene().renderScene().objects.size(), n0);
    EXPECT_TRUE(out.scene_changed);
    // Rolled down the 5 deg slope to the +y side.
    EXPECT_GT(sim->scene().renderScene().objects.back().X_WO.translation().y(), 0.05);
    return;
  }
  FAIL() << "no grasp succeeded in 10 seeds";
}

TEST(Faults, ForceSpikeAtATimeAfterTheFirstCommand) {
  auto sim = makeSim(
      "{noise: {wrench_n: 0.0}, faults: [{type: force_spike, at_s: 0.1, duration_s: 0.05, force: [0, 0, 50]}]}");
  for (int i = 0; i < 20; ++i) sim->step(0.01);  // no command yet: nothing happens
  EXPECT_LT(sim->wrench().force.norm(), 1e-9);
  ASSERT_TRUE(sim->command(hand(0.0)));
  std::vector<double> fz;
  std::vector<HealthOut> health;
  for (int i = 0; i < 30; ++i) {
    auto o = sim->step(0.01);
    health.insert(health.end(), o.health.begin(), o.health.end());
    fz.push_back(sim->wrench().force.z());
  }
  int spiked = 0;
  for (double f : fz) spiked += f > 49.0;
  EXPECT_GE(spiked, 5);
  EXPECT_LE(spiked, 6);
  EXPECT_LT(std::abs(fz.back()), 1e-9);
  ASSERT_FALSE(health.empty());
  EXPECT_EQ(health[0].source, "fault");
}

TEST(Faults, ForceSpikeWhenAContactIsFirstMade) {
  auto sim = makeSim(
      "{noise: {relative: 0.0, wrench_n: 0.0}, faults: [{type: force_spike, on_contact: true, force: [30, 0, 0]}]}");
  const Eigen::Vector2d xy(0.0, -0.05);
  const double z0 = floorZ(*sim, xy);
  placeAt(*sim, topDown({xy.x(), xy.y(), z0 + 0.03}));
  bool seen = false;
  for (int i = 0; i < 150 && !seen; ++i) {
    ASSERT_TRUE(sim->command(pose(topDown({xy.x(), xy.y(), z0 + 0.005}))));
    auto o = sim->step(0.01);
    if (!o.contact_events.empty()) {
      EXPECT_GT(sim->wrench().force.x(), 25.0);  // the same cycle as the contact (less its own force)
      seen = true;
    }
  }
  EXPECT_TRUE(seen);
}

TEST(Faults, PhantomContactIsReportedButNotFelt) {
  auto sim = makeSim(
      "{noise: {wrench_n: 0.0}, faults: [{type: phantom_contact, at_s: 0.05, duration_s: 0.2, link: panda_leftfinger, "
      "surface: bin_wall_1, normal: [1, 0, 0]}]}");
  ASSERT_TRUE(sim->command(hand(0.0)));
  std::vector<ContactEventOut> events;
  for (int i = 0; i < 40; ++i) {
    auto o = sim->step(0.01);
    events.insert(events.end(), o.contact_events.begin(), o.contact_events.end());
  }
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(events[0].made);
  ASSERT_EQ(events[0].contacts.size(), 1u);
  EXPECT_EQ(events[0].contacts[0].surface, "bin_wall_1");
  EXPECT_EQ(events[0].contacts[0].robot_link, "panda_leftfinger");
  EXPECT_LT(events[0].wrench.force.norm(), 1e-9);
  EXPECT_FALSE(events[1].made);
  EXPECT_TRUE(events[1].contacts.empty());
}

TEST(Faults, ErrorsNameTheEntry) {
  auto err = [](const std::string& text) { return parseFaults(yaml::load(text, "t")).error(); };
  EXPECT_EQ(err("[{type: earthquake, at_s: 1}]"),
            "faults[0].type: expected force_spike, phantom_contact or grasp_count, got 'earthquake'");
  EXPECT_EQ(err("[{type: force_spike}]"),
            "faults[0]: needs at_s (seconds after the first command) or on_contact: true");
  EXPECT_EQ(err("[{type: phantom_contact, at_s: 1, surface: x}]"), "faults[0].link: missing");
  EXPECT_EQ(err("[{type: force_spike, at_s: 1, force: [1, 2]}]").rfind("faults[0].force", 0), 0u);
  EXPECT_EQ(err("[{type: force_spike, at_s: 1, colour: red}]").rfind("faults[0].colour: unknown key", 0), 0u);
}

TEST(Config, ErrorsNameTheKey) {
  auto err = [](const std::string& text) { return parseSimulatorConfig(yaml::load(text, "t")).error(); };
  EXPECT_EQ(err("{arm: {speed: 1}}").rfind("arm.speed: unknown key", 0), 0u);
  EXPECT_EQ(err("{contact: {stiffness_n_per_m: -5}}"), "contact.stiffness_n_per_m: must be > 0");
  EXPECT_EQ(err("{hand: {grasp_closure: 0.2, release_closure: 0.5}}"),
            "hand.release_closure: must be in [0, hand.grasp_closure)");
  EXPECT_EQ(err("{pile_model: {end_effector: gripper}}"),
            "pile_model.end_effector: unknown end-effector 'gripper' (known: rbo_hand2, shovel)");
  EXPECT_EQ(err("{command_timeout_s: 0}"), "command_timeout_s: must be > 0");
  // Names the simulator cannot check until it knows the robot.
  const YAML::Node root = configRoot("{hand: {joints: [wrist]}}");
  auto sim = Simulator::create(robot::loadRobotSetup(root["robot"], kConfigDir).value(),
                               SimScene::create(parseSceneSpec(root["scene"], kConfigDir).value()).value(),
                               parseSimulatorConfig(root).value());
  EXPECT_EQ(sim.error(), "hand.joints: 'wrist' is not an active joint of panda");
}

TEST(Simulator, OtherArmsWorkThroughConfigWithTheTcpOnTheLastLink) {
  const std::vector<std::pair<std::string, std::string>> robots = {
      {"{urdf: ../../../../shared/data/robots/iiwa14/iiwa14_spheres_collision.urdf, base_xyz: [0, -0.4, 0], "
       "tcp_link: iiwa_link_7, tcp_xyz: [0, 0, 0.05]}",
       "{iiwa_joint_2: 0.6, iiwa_joint_4: -1.2, iiwa_joint_6: 0.8}"},
      {"{urdf: ../../../../shared/data/robots/ur5/ur5_spherized.urdf, base_xyz: [0, -0.4, 0], tcp_link: ee_link}",
       "{shoulder_lift_joint: -1.0, elbow_joint: 1.2, wrist_1_joint: -1.5}"}};
  for (const auto& [robot, q0] : robots) {
    const YAML::Node root = configRoot("{robot: " + robot + "}");
    YAML::Node r = YAML::Clone(root);
    r["arm"]["initial_positions"] = yaml::load(q0, "q0");
    auto sim = Simulator::create(robot::loadRobotSetup(r["robot"], kConfigDir).value(),
                                 SimScene::create(parseSceneSpec(r["scene"], kConfigDir).value()).value(),
                                 parseSimulatorConfig(r).value())
                   .value();
    ASSERT_TRUE(sim);
    const Eigen::Isometry3d start = sim->tcpPose();
    Eigen::Isometry3d goal = start;
    goal.translation() += Eigen::Vector3d(0.0, 0.0, -0.05);
    stream(*sim, pose(goal), 2.0);
    EXPECT_LT((sim->tcpPose().translation() - goal.translation()).norm(), 2e-3) << robot;
  }
}

}  // namespace
}  // namespace ece::simulator::test
